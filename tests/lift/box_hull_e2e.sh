#!/usr/bin/env bash
# End to end on the nuScenes keyframe with box-hull masks (docs/lift.md "The box-hull input"):
# convert, paint the truth boxes as SAM-Track masks, run every stage to boxes, and check the lift
# figures against floors set below the measured values (with the barrier class, whose 22 boxes
# the reader now keeps: kept 688 of 806, stray at ground level 41, pedestrians >= 5 points boxed
# 7 of 9; before barriers 533 of 601, 28, 7 of 9) by a margin of about one in ten: the figures are
# counts on one frame, where one object's worth of points (a pedestrian: 5-15) moves them.
# Skips (77) where ../shared/data is absent.
set -eu
zopp="$1"; data="$2/nuscenes/scene-0061_keyframe_mmdet3d_demo"; scripts="$3"
if [[ ! -d "$data" ]]; then echo "SKIP: $data absent"; exit 77; fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$zopp" convert --from nuscenes "$data" --out "$tmp/nus" >/dev/null 2>&1
/usr/bin/python3 "$scripts/box_hull_masks.py" "$tmp/nus" "$tmp/masks" 2>/dev/null
"$zopp" run "$tmp/nus" --out "$tmp/run" --until boxes --set vision.backend=import \
  --set vision.import_path="$tmp/masks" >/dev/null 2>&1
/usr/bin/python3 "$scripts/lift_box_hull_check.py" "$tmp/nus" "$tmp/run" --json "$tmp/m.json"
/usr/bin/python3 - "$tmp/m.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
checks = [("in_own_mask", m["in_own_mask"] == 806), ("kept >= 620", m["kept"] >= 620),
          ("stray_ground <= 45", m["stray_ground"] <= 45), ("peds_5_boxed >= 6", m["peds_5_boxed"] >= 6)]
bad = [name for name, ok in checks if not ok]
print("box-hull lift figures:", m)
sys.exit(f"failed: {bad}" if bad else 0)
PY
