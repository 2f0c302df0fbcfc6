#!/usr/bin/env bash
# Runs zopp's libFuzzer harnesses (fuzz/): builds them with clang into build-fuzz/ (ASan + UBSan),
# writes the seed corpora (zopp's own writers via fuzz_seeds, plus the real samples of
# ../shared/data, which stay in the build folder and are never committed), then runs each
# harness for SECONDS with a per-input timeout and memory limit, and prints one table row each.
# Not part of ctest: CI never runs it.
#
#   bash scripts/fuzz.sh 240                      # every harness, 4 minutes each
#   bash scripts/fuzz.sh 60 fuzz_pcd fuzz_npy     # some harnesses
#   ZOPP_FUZZ_JOBS=2 bash scripts/fuzz.sh 60      # two harnesses at a time
#   ZOPP_FUZZ_NO_BUILD=1 bash scripts/fuzz.sh 60 fuzz_npy   # the harnesses as built
#
# Findings land in build-fuzz/fuzz-data/artifacts/<harness>/ (crash-*, timeout-*, oom-*); the
# corpora grow in build-fuzz/fuzz-data/corpus/<harness>/ and are reused by the next run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
SECONDS_EACH="${1:-60}"
shift || true
BUILD="${ZOPP_FUZZ_BUILD:-build-fuzz}"
TIMEOUT_S="${ZOPP_FUZZ_TIMEOUT_S:-10}"     # one input running longer is a hang
RSS_MB="${ZOPP_FUZZ_RSS_MB:-2048}"         # the process's memory limit
MALLOC_MB="${ZOPP_FUZZ_MALLOC_MB:-512}"    # one allocation larger than this is an OOM finding
SHARED="$(cd .. && pwd)/shared/data"

NICE="${ZOPP_FUZZ_NICE:-10}"               # the machine is shared: fuzz at a lower priority
if [[ "${ZOPP_FUZZ_NO_BUILD:-0}" != 1 && ! -f "${BUILD}/build.ninja" ]]; then
  # -O1 with line tables: quick to build, fast enough to fuzz, readable stacks; asserts stay on
  # (no NDEBUG), so an Eigen or libstdc++ assertion is a finding too.
  CC=clang CXX=clang++ cmake -S . -B "${BUILD}" -G Ninja -DZOPP_FUZZ=ON -DZOPP_BUILD_TESTS=OFF \
    -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -gline-tables-only" >/dev/null
fi
if [[ "${ZOPP_FUZZ_NO_BUILD:-0}" != 1 ]]; then
  nice -n 10 cmake --build "${BUILD}" --target fuzzers -j 2 >/dev/null
fi

DATA="${BUILD}/fuzz-data"
mkdir -p "${DATA}"/{corpus,artifacts,logs}
rm -rf "${DATA}/seeds"
# fuzz_seeds needs all of io; fuzz_seeds_a (the file formats' seeds) is there sooner.
if [[ -x "${BUILD}/fuzz/fuzz_seeds" ]]; then
  "${BUILD}/fuzz/fuzz_seeds" "${DATA}/seeds"
else
  "${BUILD}/fuzz/fuzz_seeds_a" "${DATA}/seeds"
fi

# The config harnesses lay inputs over zopp run's real defaults (from the normal build).
ZOPP_EXE="${ZOPP_EXE:-build/bin/zopp}"
if [[ -x "${ZOPP_EXE}" ]]; then
  "${ZOPP_EXE}" run --print-config >"${DATA}/run_defaults.json"
fi
if [[ -f "${DATA}/run_defaults.json" ]]; then
  mkdir -p "${DATA}/seeds/fuzz_config_file" "${DATA}/seeds/fuzz_config_set"
  cp "${DATA}/run_defaults.json" "${DATA}/seeds/fuzz_config_file/defaults.json"
  cp scenarios/*.yaml "${DATA}/seeds/fuzz_config_file/" 2>/dev/null || true
  /usr/bin/python3 - "${DATA}/run_defaults.json" "${DATA}/seeds/fuzz_config_set/keys" <<'PY'
import json, sys
tree = json.load(open(sys.argv[1]))
lines = []
def walk(node, path):
    if isinstance(node, dict):
        for k, v in node.items():
            walk(v, path + [k])
    else:
        lines.append(".".join(path) + "=" + json.dumps(node))
walk(tree, [])
open(sys.argv[2], "w").write("\n".join(lines[:40]) + "\n")
PY
fi

# Real samples as seeds (copied into the build folder only).
if [[ -d "${SHARED}" ]]; then
  /usr/bin/python3 - "${SHARED}" "${DATA}/seeds" <<'PY'
import glob, os, shutil, sys
shared, seeds = sys.argv[1], sys.argv[2]
def put(harness, src, name=None, prefix=b"", limit=None):
    if not os.path.exists(src):
        return
    os.makedirs(os.path.join(seeds, harness), exist_ok=True)
    data = open(src, "rb").read()
    if limit is not None:  # the first lines of a large table
        data = b"".join(data.splitlines(keepends=True)[:limit])
    open(os.path.join(seeds, harness, name or os.path.basename(src)), "wb").write(prefix + data)
w = os.path.join(shared, "waymo/pvps_one_frame")
rec = open(os.path.join(w, "pvps_data_one_frame.tfrecord"), "rb").read()
# The real Frame without its camera images (Frame field 4: five JPEGs and 1920x1280 panoptic
# PNGs, 2 MB): whole, one conversion under ASan takes over the 10 s per-input timeout on a loaded
# machine, so every mutation of it would be a "hang". Kept: the real calibrations, pose, 75 laser
# labels and projected labels, walked at the protobuf wire level (no schema needed).
def strip_field(message, number):
    out, at = bytearray(), 0
    def varint(at):
        value, shift = 0, 0
        while True:
            b = message[at]; at += 1
            value |= (b & 0x7F) << shift; shift += 7
            if b < 0x80: return value, at
    while at < len(message):
        start = at
        key, at = varint(at)
        kind = key & 7
        if kind == 0: _, at = varint(at)
        elif kind == 1: at += 8
        elif kind == 5: at += 4
        elif kind == 2:
            length, at = varint(at)
            at += length
        else: raise ValueError("wire type %d" % kind)
        if key >> 3 != number:
            out += message[start:at]
    return bytes(out)
os.makedirs(os.path.join(seeds, "fuzz_waymo_frame"), exist_ok=True)
open(os.path.join(seeds, "fuzz_waymo_frame", "pvps_frame_no_images"), "wb").write(
    strip_field(rec[12:-4], 4))
for png in glob.glob(os.path.join(w, "derived/camera_panoptic/FRONT_*.png"))[:1]:
    put("fuzz_image", png, prefix=b"\0")
n = os.path.join(shared, "nuscenes")
put("fuzz_nuscenes_info", os.path.join(n, "scene-0061_keyframe_mmdet3d_demo/derived/info.json"))
put("fuzz_nuscenes_frames", os.path.join(n, "seq11_lidarseg_boxes_surroundocc/derived/frames.json"))
for f in sorted(glob.glob(os.path.join(n, "seq11_lidarseg_boxes_surroundocc/*/*.npy")))[::6]:
    if os.path.getsize(f) < 200000:
        put("fuzz_npy", f)
a = os.path.join(shared, "argoverse2/sensor_val_7fab2350")
put("fuzz_npz", os.path.join(a, "ego_motion.npz"))
put("fuzz_av2_tables", os.path.join(a, "derived/annotations.csv"), "annotations.csv", b"\0", 200)
put("fuzz_av2_tables", os.path.join(a, "derived/city_SE3_egovehicle.csv"), "poses.csv", b"\1", 200)
put("fuzz_av2_tables", os.path.join(a, "derived/calibration/egovehicle_SE3_sensor.csv"),
    "sensors.csv", b"\2")
put("fuzz_poses_csv", os.path.join(a, "derived/city_SE3_egovehicle.csv"), "av2_poses.csv", limit=20)
PY
fi

# Seeds from zopp's CLI and more real-sample seeds (scripts/fuzz_seeds.sh).
bash scripts/fuzz_seeds.sh "${DATA}/seeds" "${ZOPP_EXE}" 2>"${DATA}/logs/fuzz_seeds.log" ||
  echo "fuzz.sh: fuzz_seeds.sh failed (${DATA}/logs/fuzz_seeds.log); the run goes on" >&2

HARNESSES=("$@")
if [[ ${#HARNESSES[@]} -eq 0 ]]; then
  mapfile -t HARNESSES < <(find "${BUILD}/fuzz" -maxdepth 1 -name 'fuzz_*' -type f -executable \
                             ! -name 'fuzz_seeds*' -printf '%f\n' | sort)
fi

run_one() {
  local h="$1"
  mkdir -p "${DATA}/corpus/${h}" "${DATA}/artifacts/${h}" "${DATA}/seeds/${h}"
  local log="${DATA}/logs/${h}.log"
  local stamp="${DATA}/logs/${h}.start"
  touch "${stamp}"
  local rc=0 started
  started=$(date +%s)
  # Inputs up to 64 KiB, but the harnesses whose real seeds are whole files (a Waymo frame of
  # 2 MB, nuScenes tables) may grow to them; larger inputs would only slow every execution.
  local max_len=65536
  case "${h}" in fuzz_waymo_frame | fuzz_nuscenes_*) max_len=2200000 ;; esac
  # The harnesses that convert a (thinned) real sample per input take 1-3 s of CPU under ASan,
  # several times that in wall time on a loaded machine: their hang limit is longer.
  local timeout_s="${TIMEOUT_S}"
  case "${h}" in fuzz_waymo_frame | fuzz_nuscenes_* | fuzz_av2_tables)
    timeout_s="${ZOPP_FUZZ_SAMPLE_TIMEOUT_S:-60}" ;;
  esac
  nice -n "${NICE}" "${BUILD}/fuzz/${h}" -max_total_time="${SECONDS_EACH}" -timeout="${timeout_s}" \
    -rss_limit_mb="${RSS_MB}" -malloc_limit_mb="${MALLOC_MB}" -max_len="${max_len}" \
    -print_final_stats=1 -artifact_prefix="${DATA}/artifacts/${h}/" \
    "${DATA}/corpus/${h}" "${DATA}/seeds/${h}" >"${log}" 2>&1 || rc=$?
  local seconds=$(($(date +%s) - started))
  local execs cov ft crashes hangs ooms
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "${log}" | tail -1 | awk '{print $2}')
  cov=$(grep -o 'cov: [0-9]*' "${log}" | tail -1 | awk '{print $2}')
  ft=$(grep -o 'ft: [0-9]*' "${log}" | tail -1 | awk '{print $2}')
  # Findings of this run only (the artifact folder keeps earlier runs' too).
  count() { find "${DATA}/artifacts/${h}" -type f -name "$1" -newer "${stamp}" | wc -l; }
  crashes=$(($(count 'crash-*') + $(count 'leak-*')))
  hangs=$(count 'timeout-*')
  ooms=$(count 'oom-*')
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "${h}" "${seconds}" "${execs:-0}" \
    "${cov:-?}" "${ft:-?}" "${crashes}" "${hangs}" "${ooms}" "${rc}"
}

echo "| harness | seconds | executions | coverage (edges) | features | crashes | hangs | OOMs | exit |"
echo "|---|---|---|---|---|---|---|---|---|"
JOBS="${ZOPP_FUZZ_JOBS:-1}"
if [[ "${JOBS}" -le 1 ]]; then
  for h in "${HARNESSES[@]}"; do run_one "${h}"; done
else
  export -f run_one
  export BUILD DATA SECONDS_EACH TIMEOUT_S RSS_MB MALLOC_MB NICE
  printf '%s\n' "${HARNESSES[@]}" | xargs -P "${JOBS}" -I{} bash -c 'run_one {}'
fi
