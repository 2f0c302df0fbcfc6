#!/usr/bin/env bash
# The layering rules of docs/architecture.md, checked on every test run:
#  - core is pure: no I/O, logging or format libraries;
#  - dependencies point downward: core includes no other zopp layer, io no pipeline;
#  - synth (a stage-like library) is pure too: core only, no I/O.
set -u
root="$1"
status=0
check() {  # check DIR REGEX MESSAGE
  local hits
  hits=$(grep -rnE "$2" "$root/src/zopp/$1" --include='*.hpp' --include='*.cpp' || true)
  if [[ -n "$hits" ]]; then
    echo "layer violation in src/zopp/$1: $3"
    echo "$hits"
    status=1
  fi
}
check core '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp|tbb)' \
  "core must not do I/O, logging or parsing"
check core '#include "zopp/(io|pipeline|synth|vision|associate|lift|boxes|completion|occupancy|eval|render)/' \
  "core must not depend on higher layers"
check io '#include "zopp/(pipeline)/' "io must not depend on the pipeline"
check synth '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
  "synth must stay pure: the pipeline's synth_writer does its I/O"
check synth '#include "zopp/(io|pipeline)/' "synth depends on core only"
for stage in vision associate; do
  check $stage '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
    "$stage must stay pure: its pipeline stage does the I/O"
  check $stage '#include "zopp/(io|pipeline|eval|synth|render)/' "$stage depends on core only"
done
check lift '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
  "lift must stay pure: the pipeline's lift stage does its I/O"
check lift '#include "zopp/(io|pipeline)/' "lift depends on core only"
for lib in boxes completion; do
  check "$lib" '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
    "$lib must stay pure: the pipeline's boxes stage does its I/O"
  check "$lib" '#include "zopp/(io|pipeline|eval|synth|render)/' "$lib depends on core (and completion) only"
done
check occupancy '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
  "occupancy must stay pure: the pipeline's occupancy stage does its I/O"
check occupancy '#include "zopp/(io|pipeline|synth)/' "occupancy depends on core only"
# libtorch stays inside the plugin (src/zopp/nn/torch_plugin.cpp): nothing else includes it, so
# nothing else links it (its 288 libraries and ~0.8 s start-up, docs/vision.md).
torch_hits=$(grep -rlE '#include <(torch|ATen|c10)/' "$root/src" "$root/apps" \
               --include='*.hpp' --include='*.cpp' | grep -v 'src/zopp/nn/torch_plugin.cpp' || true)
if [[ -n "$torch_hits" ]]; then
  echo "layer violation: only src/zopp/nn/torch_plugin.cpp may include libtorch headers"
  echo "$torch_hits"
  status=1
fi
check nn '#include "zopp/(io|pipeline|eval|synth|render|vision)/' "nn depends on nothing of zopp"
if [[ $status -eq 0 ]]; then echo "layers ok"; fi
exit $status
