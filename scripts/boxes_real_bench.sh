#!/usr/bin/env bash
# The boxes stage on real LiDAR with truth point labels (docs/boxes.md, "Real data"): converts
# the nuScenes seq11 and Argoverse 2 samples of ../shared/data, runs the boxes stage alone on
# their truth labels (boxes.labels=truth) and prints the box accuracy tables (vehicle and
# pedestrian; AP3D/BEV at IoU 0.7 and 0.5, recall at 1 and 2 m, median errors, yaw > 30 deg)
# per points-in-box bucket. Not part of ctest (tests/boxes/boxes_real_test.cpp gates the floors).
#   scripts/boxes_real_bench.sh [BUILD_DIR] [WORK_DIR] [--set KEY=VALUE ...]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-${ROOT}/build}"
WORK="${2:-$(mktemp -d)}"
shift $(( $# >= 2 ? 2 : $# ))
EXTRA=("$@")  # --set KEY=VALUE ... for every run
DATA="${ROOT}/../shared/data"
ZOPP="${BUILD}/bin/zopp"
ACC="${BUILD}/bin/boxes_accuracy"
[[ -x "${ZOPP}" && -x "${ACC}" ]] || { echo "build zopp and boxes_accuracy first" >&2; exit 1; }
run_one() {  # name dataset source-folder
  local name="$1" from="$2" src="$3"
  if [[ ! -d "${src}" ]]; then echo "${name}: ${src} absent, skipped"; return; fi
  [[ -f "${WORK}/${name}/sequence.json" ]] || "${ZOPP}" convert --from "${from}" "${src}" --out "${WORK}/${name}" >/dev/null
  rm -rf "${WORK}/${name}-run"
  "${ZOPP}" run "${WORK}/${name}" --out "${WORK}/${name}-run" --from boxes --until boxes \
    --set boxes.labels=truth "${EXTRA[@]}" >/dev/null
  echo "## ${name}"
  "${ACC}" "${WORK}/${name}/gt/boxes.json" "${WORK}/${name}-run/boxes.json" vehicle pedestrian
}
run_one nuscenes-seq11 nuscenes "${DATA}/nuscenes/seq11_lidarseg_boxes_surroundocc"
run_one av2 av2 "${DATA}/argoverse2/sensor_val_7fab2350"
