#!/usr/bin/env bash
# The layering rules of docs/architecture.md, checked on every test run:
#  - core is pure: no I/O, logging or format libraries;
#  - dependencies point downward: core includes no other zopp layer, io no pipeline;
#  - synth (a stage-like library) is pure too: core only, no I/O;
#  - io is in layers: zopp's own formats (zopp::io) include no dataset converter and no
#    point-file format; each converter (waymo, nuscenes, av2, kitti, generic) includes no other;
#    only waymo includes protobuf; nothing above io includes a converter or a point-file format,
#    and no library above io links one (CMake DEPS).
#  - ground (the ground model) is pure and depends on core only.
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
check io '#include "zopp/batch/' "io must not depend on batch (it sits above the pipeline)"
check pipeline '#include "zopp/batch/' "the pipeline must not depend on batch (it sits above it)"
check pipeline '#include "zopp/commands/' "the pipeline must not depend on the commands (they sit above it)"
check io '#include "zopp/commands/' "io must not depend on the commands"
check commands '#include "zopp/batch/' "the commands must not depend on batch (it sits above them)"
check synth '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
  "synth must stay pure: the pipeline's synth_writer does its I/O"
check synth '#include "zopp/(io|pipeline)/' "synth depends on core only"
for stage in vision associate; do
  check $stage '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
    "$stage must stay pure: its pipeline stage does the I/O"
  check $stage '#include "zopp/(io|pipeline|eval|synth|render)/' "$stage depends on core only"
done
check ground '#include <(fstream|iostream|cstdio|filesystem|spdlog|fmt|nlohmann|opencv2|yaml-cpp)' \
  "ground must stay pure: its callers do the I/O"
check ground '#include "zopp/(io|pipeline|eval|synth|render|vision|associate|lift|boxes|completion|occupancy)/' \
  "ground depends on core only"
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
check parallel '#include "zopp/' "parallel is below every zopp layer"

# io in layers.
converters='waymo|nuscenes|av2|kitti|generic'
check_files() {  # check_files REGEX MESSAGE FILE...
  local regex="$1" message="$2" hits
  shift 2
  hits=$(grep -nE "$regex" "$@" /dev/null || true)
  if [[ -n "$hits" ]]; then
    echo "layer violation: $message"
    echo "$hits"
    status=1
  fi
}
own_io=$(find "$root/src/zopp/io" -maxdepth 1 \( -name '*.hpp' -o -name '*.cpp' \))
check_files "#include \"zopp/io/($converters|convert|pointcloud)/" \
  "zopp's own formats (src/zopp/io/*) include no converter and no point-file format" $own_io
for c in waymo nuscenes av2 kitti generic; do
  others=$(echo "$converters" | tr '|' '\n' | grep -vx "$c" | paste -sd'|')
  check "io/$c" "#include \"zopp/io/($others)/" "the $c converter includes no other converter"
  check "io/$c" '#include "zopp/io/convert/(convert)' "the $c converter does not dispatch"
done
for c in nuscenes av2 kitti; do
  check "io/$c" '#include "zopp/io/pointcloud/' "the $c converter reads no point-file format"
done
check io/pointcloud "#include \"zopp/io/($converters|convert)/" "point-file formats are below the converters"
protobuf=$(grep -rlnE '#include [<"](google/protobuf|[^">]*\.pb\.h)' "$root/src" "$root/apps" \
  --include='*.hpp' --include='*.cpp' | grep -v "^$root/src/zopp/io/waymo/" |
  grep -vx "$root/src/zopp/io/export/waymo_export.cpp" || true)
if [[ -n "$protobuf" ]]; then
  echo "layer violation: only src/zopp/io/waymo and the Waymo writer (io/export/waymo_export.cpp) include protobuf"
  echo "$protobuf"
  status=1
fi
for dir in core parallel synth eval render vision associate lift completion boxes occupancy pipeline; do
  check "$dir" "#include \"zopp/io/($converters|convert|pointcloud)/" \
    "$dir includes no dataset converter and no point-file format (zopp::io's own formats only)"
  cmake_file="$root/src/zopp/$dir/CMakeLists.txt"
  check_files "zopp::io_($converters|convert|points)|zopp_waymo_proto|protobuf" \
    "src/zopp/$dir links no converter, point-file format or protobuf" "$cmake_file"
done
# In io's CMakeLists, protobuf (through zopp_waymo_proto) goes into io_waymo only.
io_cmake="$root/src/zopp/io/CMakeLists.txt"
proto_users=$(awk '/^zopp_add_library\(/ { lib = $1 } /zopp_waymo_proto|protobuf::/ && lib != "" { print lib }
                   /\)[[:space:]]*$/ { if (lib != "") done = 1 } done { lib = ""; done = 0 }' "$io_cmake" |
              sort -u)
if [[ -n "$proto_users" && "$proto_users" != "zopp_add_library(io_waymo" ]]; then
  echo "layer violation: in src/zopp/io/CMakeLists.txt only io_waymo links protobuf, not:"
  echo "$proto_users"
  status=1
fi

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
