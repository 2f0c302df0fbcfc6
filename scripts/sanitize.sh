#!/usr/bin/env bash
# Builds zopp with sanitizers into its own folder and runs unit tests under them; any report
# fails (halt_on_error; UBSan is built with -fno-sanitize-recover, see cmake/ZoppTargets.cmake).
#
#   bash scripts/sanitize.sh                      # ASan + UBSan, build-asan/, the CI subset
#   bash scripts/sanitize.sh thread               # TSan, build-tsan/, the thread-sensitive tests
#   bash scripts/sanitize.sh address,undefined core_tests io_tests   # chosen test binaries
#
# The CI subset (ZOPP_SANITIZE_TESTS): the in-process suites of the core, every file format and
# the evaluation, which need neither the zopp binary nor libtorch, so the sanitizer build is core,
# io and eval only (the suites that run zopp would need all of it built a second time, past CI's
# 25 minutes cold). docs/reliability.md: what it costs and what it found.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
SANITIZERS="${1:-address,undefined}"
shift || true
if [[ "${SANITIZERS}" == thread ]]; then
  BUILD="${ZOPP_SANITIZE_BUILD:-build-tsan}"
  # The in-process suites of TBB-parallel code with their 1-vs-2-thread identity tests (DBSCAN,
  # the synthetic world's renderers, the vision oracle and association, the ground fit); the
  # suites that start zopp would need the whole tree built with TSan (docs/reliability.md).
  DEFAULT_TESTS=(lift_tests synth_tests vision_tests ground_tests)
else
  BUILD="${ZOPP_SANITIZE_BUILD:-build-asan}"
  DEFAULT_TESTS=(core_tests io_tests eval_tests)
fi
TESTS=("$@")
if [[ ${#TESTS[@]} -eq 0 ]]; then
  read -r -a TESTS <<<"${ZOPP_SANITIZE_TESTS:-${DEFAULT_TESTS[*]}}"
fi

export CCACHE_BASEDIR="${PWD}"
export CCACHE_NOHASHDIR=1
BUILD_TYPE=()
if [[ "${SANITIZERS}" == thread ]]; then
  # -O1 -g1: TSan's reports need line numbers, not full debug info (quicker to build than the
  # default -O2 -g).
  BUILD_TYPE=(-DCMAKE_BUILD_TYPE=TSan "-DCMAKE_CXX_FLAGS_TSAN=-O1 -g1")
fi
cmake -S . -B "${BUILD}" -G Ninja -DZOPP_SANITIZE="${SANITIZERS}" -DZOPP_BUILD_TESTS=ON \
  -DZOPP_BUILD_BENCHMARKS=OFF -DZOPP_WERROR="${ZOPP_WERROR:-OFF}" "${BUILD_TYPE[@]}" >/dev/null
cmake --build "${BUILD}" --target "${TESTS[@]}" -j "$(nproc)"

# verify_asan_link_order=0: the bad-environment tests preload a fault-injection library into
# the zopp they start. Leak checking stays on.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:verify_asan_link_order=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# TSan: every report of a run is kept (halt_on_error=0) in ${BUILD}/tsan-logs/ and sorted by
# scripts/tsan_report.py, because with Debian's uninstrumented libtbb the reports that remain
# after scripts/tsan.supp are the fork/join edges TSan cannot see (docs/reliability.md): each run
# is read, not passed or failed on a count. Any report still makes the status 1.
TSAN_LOGS="${PWD}/${BUILD}/tsan-logs"
export TSAN_OPTIONS="halt_on_error=0:history_size=7:second_deadlock_stack=1:suppressions=${PWD}/scripts/tsan.supp:log_path=${TSAN_LOGS}/tsan"
status=0
if [[ "${SANITIZERS}" == thread ]]; then
  rm -rf "${TSAN_LOGS}"
  mkdir -p "${TSAN_LOGS}"
fi
for test in "${TESTS[@]}"; do
  echo "sanitize (${SANITIZERS}): ${test}" >&2
  if [[ "${SANITIZERS}" == thread ]]; then
    export TSAN_OPTIONS="${TSAN_OPTIONS%:log_path=*}:log_path=${TSAN_LOGS}/${test}"
  fi
  "${BUILD}/bin/${test}" --gtest_brief=1 || status=1
done
if [[ "${SANITIZERS}" == thread ]] && compgen -G "${TSAN_LOGS}/*" >/dev/null; then
  /usr/bin/python3 scripts/tsan_report.py "${TSAN_LOGS}"/*
fi
exit "${status}"
