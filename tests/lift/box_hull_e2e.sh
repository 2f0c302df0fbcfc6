#!/usr/bin/env bash
# End to end on the nuScenes keyframe with box-hull masks (docs/lift.md "The box-hull input"):
# convert, paint the truth boxes as SAM-Track masks, run every stage to boxes, and check the lift
# figures against floors set from the measured values (session 7, DBSCAN radius 3 x the median
# k-distance: in own mask 852, kept 746, kept of the 776 points >= 0.2 m above their box bottom
# 724, stray 161, stray in no box 74, stray at ground level 26, pedestrians >= 5 points boxed 7 of
# 9 (6 of the 6 with >= 5 points in their own mask), vehicle AP3D@0.5 25.0, pedestrian 10.2) by a
# margin of about one in ten: the figures are counts on one frame, where one object's worth of
# points (a pedestrian: 5-15) moves them (kept >= 672 and 652 are 0.9 x 746 and 724). The AP
# floors are one box below the measured values (one of the 12 vehicles with points moves vehicle
# AP by ~8, one of the ~27 pedestrians moves pedestrian AP by ~4). Then the measuring tools are
# checked against each other: the truth labels of box_hull_truth_labels.py (lift at its best)
# must score every in-own-mask point kept but those of boxes whose masks association merged (8
# barrier points), and no stray.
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
cp -r "$tmp/run" "$tmp/truth" && rm "$tmp/truth/boxes.json"
/usr/bin/python3 "$scripts/box_hull_truth_labels.py" "$tmp/nus" "$tmp/truth" 2>/dev/null
/usr/bin/python3 "$scripts/lift_box_hull_check.py" "$tmp/nus" "$tmp/truth" --json "$tmp/t.json" \
  >/dev/null
/usr/bin/python3 - "$tmp/m.json" "$tmp/t.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
t = json.load(open(sys.argv[2]))
checks = [("in_own_mask == 852", m["in_own_mask"] == 852), ("kept >= 672", m["kept"] >= 672),
          ("in_own_mask_above_band == 776", m["in_own_mask_above_band"] == 776),
          ("kept_above_band >= 652", m["kept_above_band"] >= 652),
          ("stray <= 177", m["stray"] <= 177), ("stray_no_box <= 82", m["stray_no_box"] <= 82),
          ("stray_ground <= 29", m["stray_ground"] <= 29), ("peds_5_boxed >= 6", m["peds_5_boxed"] >= 6),
          ("peds_5_in_mask_boxed >= peds_5_in_mask - 1",
           m["peds_5_in_mask_boxed"] >= m["peds_5_in_mask"] - 1),
          ("vehicle_ap3d_05 >= 16", (m["vehicle_ap3d_05"] or 0) >= 16),
          ("pedestrian_ap3d_05 >= 6", (m["pedestrian_ap3d_05"] or 0) >= 6),
          ("truth labels: kept >= in_own_mask - 8", t["kept"] >= t["in_own_mask"] - 8),
          ("truth labels: stray == 0", t["stray"] == 0)]
bad = [name for name, ok in checks if not ok]
print("box-hull lift figures:", m)
print("truth labels:", {k: t[k] for k in ("in_own_mask", "kept", "stray")})
sys.exit(f"failed: {bad}" if bad else 0)
PY
