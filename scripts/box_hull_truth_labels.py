#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Lift at its best on box-hull input: truth point labels in lift's output format.

Usage: box_hull_truth_labels.py SEQ RUN [--all-in-box]

SEQ: the zopp sequence with gt/boxes.json; RUN: a run fed box-hull masks
(scripts/box_hull_masks.py) whose masks/ and points/ exist (`zopp run ... --until lift`).
Overwrites RUN/points/NNNNNN.bin: every LiDAR point inside a truth box that projects onto that
box's own painted hull (the points lift could keep at best, lift_box_hull_check.py's
`in_own_mask`) gets the box's class and the global id that association gave its masks; every
other point is unlabeled. With --all-in-box every point inside a truth box is labeled (what a
mask of every object's own visible pixels would give). Then
  zopp run SEQ --out RUN --from boxes --until boxes
  lift_box_hull_check.py SEQ RUN
measures the boxes stage on perfect lift labels: the difference from the full run is what lift
costs, the rest of the gap to the goals is the boxes stage's (docs/lift.md, session 6).
A truth box whose masks got no global id keeps its points unlabeled (lift could not label them
either). Standard library and numpy only.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import box_hull_masks as bh  # noqa: E402
import lift_box_hull_check as ck  # noqa: E402

# core::ClassId in id order (src/zopp/core/taxonomy.hpp).
CLASS_IDS = ["unlabeled", "car", "truck", "bus", "other_vehicle", "motorcyclist", "bicyclist",
             "pedestrian", "sign", "traffic_light", "pole", "construction_cone", "bicycle",
             "motorcycle", "building", "vegetation", "tree_trunk", "curb", "road", "lane_marker",
             "other_ground", "walkable", "sidewalk", "barrier"]


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__, file=sys.stderr)
        return 0 if len(argv) == 2 else 1
    seq, run, all_in_box = argv[1], argv[2], "--all-in-box" in argv
    info = bh.load_json(os.path.join(seq, "sequence.json"))
    frames = len(bh.load_json(os.path.join(seq, "poses.json"))["frames"])
    by_frame, classes = bh.boxes_by_frame(bh.load_json(os.path.join(seq, "gt", "boxes.json")),
                                          frames)
    # Truth id -> global id (association may merge two boxes' masks: the last one wins, as in
    # the check's own mapping, so that the two agree).
    truth_to_global = {t: g for g, t in ck.global_to_truth(run).items()}
    for f in range(frames):
        path = os.path.join(run, "points", f"{f:06d}.bin")
        if not os.path.exists(path):
            bh.fail(f"{path}: missing (run the pipeline to lift first)")
        pts = ck.read_points(seq, info, f)
        labels = np.zeros((len(pts), 2), dtype=np.uint32)
        if np.fromfile(path, dtype=np.uint32).size != labels.size:
            bh.fail(f"{path}: {len(pts)} points expected (another sequence's run?)")
        hits = None if all_in_box else ck.own_mask_hits(pts, info, by_frame[f])
        for tid, box in by_frame[f]:
            if tid not in truth_to_global or classes[tid] not in CLASS_IDS:
                continue
            for i in np.nonzero(ck.in_box(pts, box))[0]:
                if hits is None or tid in hits[i]:
                    labels[i] = (CLASS_IDS.index(classes[tid]), truth_to_global[tid])
        bh.write_atomic(path, labels.tobytes())
    print(f"box_hull_truth_labels: wrote {frames} frames of labels to {run}/points",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
