#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Box bottoms against the truth, by range: how well the ground model holds far out.

Usage: box_bottom_by_range.py SEQ RUN [--classes car,truck,bus,other_vehicle] [--compare RUN_B]

SEQ: a zopp sequence with gt/boxes.json; RUN: a run with boxes.json (e.g. the truth-label runs of
scripts/boxes_real_bench.sh). Both hold boxes in each frame's vehicle frame. Every truth box of
the classes is matched to the nearest predicted box of those classes in the same frame whose
centre lies within 2 m (BEV). Per range bin (horizontal distance of the truth centre), prints the
number matched and the median of predicted bottom minus truth bottom (centre z - height / 2).
The boxes stage puts a box's bottom on zopp::ground's height under its centre, so far out this is
that model's error (docs/lift.md, session 6). With --compare RUN_B, also lists every truth box
whose vertical IoU (overlap over union of the [bottom, top] intervals) differs by more than 0.03
between RUN and RUN_B, with both intervals: a ground change that fixes the median can still
move single boxes across the 0.7 IoU line. Standard library and numpy only.
"""
import json
import os
import sys

import numpy as np

BINS_M = [(0, 40), (40, 80), (80, 120), (120, 250)]
MATCH_M = 2.0


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)["tracks"]
    except (OSError, ValueError, KeyError) as e:
        print(f"box_bottom_by_range: {path}: {e}", file=sys.stderr)
        sys.exit(1)


def bottom(box):
    return box["center"][2] - box["size"][2] / 2


def top(box):
    return box["center"][2] + box["size"][2] / 2


def interval(box):
    return f"[{bottom(box):+.2f}, {top(box):+.2f}]"


def z_iou(a, b):
    inter = max(0.0, min(top(a), top(b)) - max(bottom(a), bottom(b)))
    return inter / (max(top(a), top(b)) - min(bottom(a), bottom(b)))


def by_frame(tracks, classes):
    boxes = {}
    for track in tracks:
        if track["class"] in classes:
            for box in track["boxes"]:
                boxes.setdefault(box["frame"], []).append(box)
    return boxes


def nearest(boxes, centre):
    """The box whose centre lies nearest centre (BEV) within MATCH_M, or None."""
    near = [(np.hypot(*(np.array(p["center"][:2]) - centre)), i) for i, p in enumerate(boxes)]
    near = [n for n in near if n[0] < MATCH_M]
    return boxes[min(near)[1]] if near else None


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__, file=sys.stderr)
        return 0 if len(argv) == 2 else 1
    classes = {"car", "truck", "bus", "other_vehicle"}
    if "--classes" in argv:
        classes = set(argv[argv.index("--classes") + 1].split(","))
    truth = load(os.path.join(argv[1], "gt", "boxes.json"))
    pred = by_frame(load(os.path.join(argv[2], "boxes.json")), classes)
    other = None
    if "--compare" in argv:
        other = by_frame(load(os.path.join(argv[argv.index("--compare") + 1], "boxes.json")),
                         classes)
    errors = []  # (range, predicted bottom - truth bottom)
    for track in truth:
        if track["class"] not in classes:
            continue
        for box in track["boxes"]:
            centre = np.array(box["center"][:2])
            a = nearest(pred.get(box["frame"], []), centre)
            if a is not None:
                errors.append((float(np.hypot(*centre)), bottom(a) - bottom(box)))
            b = nearest(other.get(box["frame"], []), centre) if other is not None else None
            if a is not None and b is not None and abs(z_iou(a, box) - z_iou(b, box)) > 0.03:
                print(f"track {track.get('id')} frame {box['frame']} range "
                      f"{np.hypot(*centre):.0f} m: truth {interval(box)}, RUN {interval(a)} "
                      f"zIoU {z_iou(a, box):.2f}, RUN_B {interval(b)} zIoU {z_iou(b, box):.2f}")
    print("| range | matched | median bottom error |")
    print("| --- | --- | --- |")
    for lo, hi in BINS_M:
        e = [err for r, err in errors if lo <= r < hi]
        median = f"{np.median(e):+.2f} m" if e else "-"
        print(f"| {lo}-{hi} m | {len(e)} | {median} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
