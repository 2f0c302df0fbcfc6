#!/usr/bin/env bash
# zopp's one setup command: installs the Debian packages the build needs, then configures and
# builds everything (library, CLI, tests, benchmarks) into build/.
#
#   bash scripts/setup.sh            # as root, or with sudo available
#   ZOPP_SKIP_APT=1 bash scripts/setup.sh   # packages already there: configure and build only
#   ZOPP_BUILD_DIR=out bash scripts/setup.sh
#   ZOPP_WERROR=ON bash scripts/setup.sh    # warnings as errors (what CI does)
#
# Nothing is downloaded at build time: every dependency is a Debian package.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# One line per need; only the OpenCV modules zopp uses (core, imgproc, imgcodecs).
PACKAGES=(
  cmake ninja-build g++ ccache pkg-config    # toolchain; ccache makes rebuilds cheap
  libeigen3-dev                              # geometry
  libtbb-dev                                 # parallel loops
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev  # images
  libjpeg-dev                                # libjpeg-turbo: camera JPEGs decoded straight to RGB
  zlib1g-dev                                 # npz (deflate, CRC-32), Waymo range images
  libpng-dev                                 # SAM-Track palette masks (indices, not colours)
  protobuf-compiler libprotobuf-dev          # Waymo Frame records (protoc at build time)
  nlohmann-json3-dev libyaml-cpp-dev         # JSON formats, YAML config
  libcli11-dev libfmt-dev                    # command line, formatting
  libgtest-dev libgmock-dev libbenchmark-dev # tests and benchmarks
  python3-numpy                              # tests: numpy reads our .npz back
  jq perl                                    # tests: scripts/check_outputs.sh normalises run.json
  libtorch-dev python3-torch                 # vision backend (TorchScript); tests make models
  libopenblas0-openmp                        # libtorch's BLAS: the reference one is ~4x slower
  clang libclang-rt-14-dev                   # fuzz harnesses (libFuzzer), sanitizer runtimes
  python3-protobuf                           # tests: Waymo export read back by Python protobuf
  chromium libjs-three                       # zopp view: the browser test, three.js inlined
  slurm-wlm munge                            # zopp batch: the test's one-node Slurm cluster
  valgrind                                   # bench/vision_instructions.sh: instructions per image (callgrind)
)

if [[ "${ZOPP_SKIP_APT:-0}" != 1 ]]; then
  SUDO=""
  if [[ "$(id -u)" -ne 0 ]]; then SUDO="sudo"; fi
  echo "setup: installing ${#PACKAGES[@]} Debian packages" >&2
  $SUDO apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends \
    "${PACKAGES[@]}" >/dev/null
fi

BUILD_DIR="${ZOPP_BUILD_DIR:-build}"
# ccache hits across clones in other folders (CI builds a fresh clone each time): paths are
# rewritten relative to the checkout, and the working directory kept out of the hash.
export CCACHE_BASEDIR="${PWD}"
export CCACHE_NOHASHDIR=1
echo "setup: configuring and building into ${BUILD_DIR}/" >&2
# Warnings are errors only where asked (CI: ZOPP_WERROR=ON); a user's build never inherits it.
cmake -S . -B "${BUILD_DIR}" -G Ninja -DZOPP_BUILD_TESTS=ON -DZOPP_BUILD_BENCHMARKS=ON \
  -DZOPP_WERROR="${ZOPP_WERROR:-OFF}" >/dev/null
cmake --build "${BUILD_DIR}" -j "$(nproc)"
echo "setup: done; the CLI is ${BUILD_DIR}/bin/zopp (try: ${BUILD_DIR}/bin/zopp --help)" >&2
