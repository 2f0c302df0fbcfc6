#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The lift figures of issue 17 on a run fed box-hull masks (scripts/box_hull_masks.py).

Usage: lift_box_hull_check.py SEQ RUN [--json OUT] [--strays]

SEQ: the zopp sequence with gt/boxes.json; RUN: a `zopp run SEQ --set vision.backend=import
--set vision.import_path=MASKS` folder (masks/tracks.json, points/, and boxes.json if the boxes
stage ran). Prints, summed over frames (docs/lift.md "Box-hull input"):
  object_points   LiDAR points inside a truth box (upright box test, vehicle frame)
  in_own_mask     of those, the points that project (nearest pixel) onto their own box's hull in
                  some camera, as the painter drew it (nearest box per pixel): what lift can keep at best
  kept            of in_own_mask, the points lift labels with their box's global id
  in_own_mask_above_band, kept_above_band  the same for the points at least 0.2 m (lift's
                  ground clearance) above their box's bottom: closer to the ground than that a
                  return is not told from the road at a LiDAR's range noise (docs/lift.md)
  stray           points lift gives an object's id that lie outside that object's truth box
  stray_ground    of those, the ones below the object's box bottom + 0.3 m
  stray_no_box    points lift gives an object id that lie in no truth box at all
  peds_5          truth pedestrians with >= 5 points in their box
  peds_5_boxed    of those, the ones with a predicted box of the same global id (boxes.json)
  peds_5_in_mask  truth pedestrians with >= 5 of their points in their own painted hull (a
                  hull painted over by a nearer box leaves lift nothing to box)
  peds_5_in_mask_boxed  of those, the ones with a predicted box of the same global id
  --strays        also prints one line per stray point (to stderr): frame, its object's truth id
                  and class, point index, height above that box's bottom, range minus the box
                  centre's (negative: in front), the truth box it lies in (-1: none) and its
                  distance from the nearest point the object kept inside its own box
  ap3d_05         vehicle and pedestrian AP3D at IoU 0.5 (upright 3D IoU, all truth boxes with
                  points, greedy matching by score, all-point interpolated AP): an approximation
                  of `zopp eval`'s Waymo AP, which uses 0.7 for vehicles
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import box_hull_masks as bh  # noqa: E402

VEHICLE = {"car", "truck", "bus", "other_vehicle"}
GROUND_BAND_M = 0.3
CLEARANCE_M = 0.2  # lift.ground_clearance_m's default (docs/lift.md)


def read_points(seq, info, frame):
    clouds = []
    for lidar in info["lidars"]:
        path = os.path.join(seq, "frames", f"{frame:06d}", f"lidar_{lidar['name']}.bin")
        clouds.append(np.fromfile(path, dtype=np.float32).reshape(-1, 4)[:, :3])
    return np.concatenate(clouds)


def read_labels(run, frame):
    raw = np.fromfile(os.path.join(run, "points", f"{frame:06d}.bin"), dtype=np.uint32)
    return raw.reshape(-1, 2)[:, 1]  # (class | reserved << 16, instance)


def in_box(points, box):
    c, s = np.cos(box["heading"]), np.sin(box["heading"])
    d = points - np.array(box["center"])
    x = c * d[:, 0] + s * d[:, 1]
    y = -s * d[:, 0] + c * d[:, 1]
    l, w, h = box["size"]
    return (np.abs(x) <= l / 2) & (np.abs(y) <= w / 2) & (np.abs(d[:, 2]) <= h / 2)


def own_mask_hits(points, info, boxes):
    """Per point, the set of truth ids whose painted hull covers it in some camera."""
    hits = [set() for _ in range(len(points))]
    for cam in info["cameras"]:
        image = bh.camera_mask(cam, boxes)
        T = np.linalg.inv(np.array(cam["T_vehicle_camera"]))
        p = points @ T[:3, :3].T + T[:3, 3]
        fx, fy, cx, cy = cam["K"]
        ok = p[:, 2] > 1e-3
        u = np.rint(fx * p[:, 0] / np.where(ok, p[:, 2], 1) + cx).astype(np.int64)
        v = np.rint(fy * p[:, 1] / np.where(ok, p[:, 2], 1) + cy).astype(np.int64)
        ok &= (u >= 0) & (u < cam["width"]) & (v >= 0) & (v < cam["height"])
        for i in np.nonzero(ok)[0]:
            if image[v[i], u[i]] != 0:
                hits[i].add(int(image[v[i], u[i]]))
    return hits


def global_to_truth(run):
    tracks = bh.load_json(os.path.join(run, "masks", "tracks.json"))["cameras"]
    return {t["global_id"]: t["id"] for cam in tracks.values() for t in cam if t["global_id"]}


def iou_upright(a, b):
    """3D IoU of two upright boxes: BEV polygon intersection (convex clipping) x z overlap."""
    def rect(box):
        c = bh.box_corners(box["center"], box["size"], box["heading"])
        return c[[0, 2, 6, 4], :2]  # z-low corners in order around the box
    def clip(poly, a0, a1):
        out = []
        for i in range(len(poly)):
            p, q = poly[i], poly[(i + 1) % len(poly)]
            side = lambda r: (a1[0] - a0[0]) * (r[1] - a0[1]) - (a1[1] - a0[1]) * (r[0] - a0[0])
            sp, sq = side(p), side(q)
            if sp >= 0:
                out.append(p)
            if sp * sq < 0:
                out.append(p + sp / (sp - sq) * (q - p))
        return out
    def area(poly):
        return 0.5 * abs(sum(poly[i][0] * poly[(i + 1) % len(poly)][1] -
                             poly[(i + 1) % len(poly)][0] * poly[i][1] for i in range(len(poly))))
    ra, rb = rect(a), rect(b)
    if area(list(ra)) > 0 and np.cross(ra[1] - ra[0], ra[2] - ra[1]) < 0:
        ra = ra[::-1]
    poly = list(rb)
    for i in range(4):
        if not poly:
            break
        poly = clip(poly, ra[i], ra[(i + 1) % 4])
    inter_bev = area(poly) if len(poly) >= 3 else 0.0
    za = (a["center"][2] - a["size"][2] / 2, a["center"][2] + a["size"][2] / 2)
    zb = (b["center"][2] - b["size"][2] / 2, b["center"][2] + b["size"][2] / 2)
    inter = inter_bev * max(0.0, min(za[1], zb[1]) - max(za[0], zb[0]))
    vol = lambda x: x["size"][0] * x["size"][1] * x["size"][2]
    return inter / (vol(a) + vol(b) - inter) if inter > 0 else 0.0


def average_precision(truth, preds, threshold):
    """truth: [(frame, box)], preds: [(frame, score, box)]; greedy by score."""
    if not truth:
        return None
    used = set()
    tp = []
    for frame, _, box in sorted(preds, key=lambda p: -p[1]):
        best, best_iou = None, threshold
        for k, (tf, tb) in enumerate(truth):
            if tf == frame and k not in used:
                iou = iou_upright(box, tb)
                if iou >= best_iou:
                    best, best_iou = k, iou
        tp.append(best is not None)
        if best is not None:
            used.add(best)
    tp = np.array(tp, dtype=float)
    if len(tp) == 0:
        return 0.0
    recall = np.cumsum(tp) / len(truth)
    precision = np.cumsum(tp) / np.arange(1, len(tp) + 1)
    ap, prev_r = 0.0, 0.0
    for i in range(len(tp)):  # all-point interpolation: max precision at recall >= r
        ap += (recall[i] - prev_r) * precision[i:].max()
        prev_r = recall[i]
    return 100.0 * ap


def print_strays(frame, tid, classes, pts, stray, own, box, boxes):
    """One line per stray point of truth object tid (docs/lift.md, "Session 8")."""
    bottom = box["center"][2] - box["size"][2] / 2
    centre_range = np.hypot(box["center"][0], box["center"][1])
    for i in stray:
        inside = [t for t, b in boxes if t != tid and in_box(pts[i:i + 1], b)[0]]
        d_own = np.linalg.norm(pts[own] - pts[i], axis=1).min() if len(own) else float("nan")
        print(frame, tid, classes[tid], int(i), f"{pts[i, 2] - bottom:.2f}",
              f"{np.hypot(pts[i, 0], pts[i, 1]) - centre_range:.2f}",
              inside[0] if inside else -1, f"{d_own:.2f}", file=sys.stderr)


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__, file=sys.stderr)
        return 0 if len(argv) == 2 else 1
    seq, run = argv[1], argv[2]
    out = argv[argv.index("--json") + 1] if "--json" in argv else None
    show_strays = "--strays" in argv
    info = bh.load_json(os.path.join(seq, "sequence.json"))
    frames = len(bh.load_json(os.path.join(seq, "poses.json"))["frames"])
    by_frame, classes = bh.boxes_by_frame(bh.load_json(os.path.join(seq, "gt", "boxes.json")),
                                          frames)
    g2t = global_to_truth(run)
    r = dict(object_points=0, in_own_mask=0, kept=0, in_own_mask_above_band=0, kept_above_band=0,
             stray=0, stray_ground=0, stray_no_box=0, peds_5=0, peds_5_boxed=0, peds_5_in_mask=0, peds_5_in_mask_boxed=0)
    pred_path = os.path.join(run, "boxes.json")
    pred = bh.load_json(pred_path)["tracks"] if os.path.exists(pred_path) else []
    boxed = {(b["frame"], g2t.get(t["id"])) for t in pred for b in t["boxes"]}
    truth_ap = {"vehicle": [], "pedestrian": []}
    for f in range(frames):
        pts = read_points(seq, info, f)
        inst = read_labels(run, f)
        truth_of = np.array([g2t.get(int(g), -1) if g else 0 for g in inst])
        hits = own_mask_hits(pts, info, by_frame[f])
        inside_any = np.zeros(len(pts), dtype=bool)
        for tid, box in by_frame[f]:
            m = in_box(pts, box)
            inside_any |= m
            n = int(m.sum())
            r["object_points"] += n
            own = np.array([tid in hits[i] for i in np.nonzero(m)[0]], dtype=bool)
            idx = np.nonzero(m)[0][own]
            r["in_own_mask"] += len(idx)
            r["kept"] += int((truth_of[idx] == tid).sum())
            bottom = box["center"][2] - box["size"][2] / 2
            above = idx[pts[idx, 2] >= bottom + CLEARANCE_M]
            r["in_own_mask_above_band"] += len(above)
            r["kept_above_band"] += int((truth_of[above] == tid).sum())
            labelled = np.nonzero(truth_of == tid)[0]
            stray = labelled[~m[labelled]]
            if show_strays:
                print_strays(f, tid, classes, pts, stray, labelled[m[labelled]], box, by_frame[f])
            r["stray"] += len(stray)
            r["stray_ground"] += int((pts[stray, 2] < bottom + GROUND_BAND_M).sum())
            group = "vehicle" if classes[tid] in VEHICLE else classes[tid]
            if n > 0 and group in truth_ap:
                truth_ap[group].append((f, box))
            if classes[tid] == "pedestrian" and n >= 5:
                r["peds_5"] += 1
                r["peds_5_boxed"] += int((f, tid) in boxed)
            if classes[tid] == "pedestrian" and len(idx) >= 5:
                r["peds_5_in_mask"] += 1
                r["peds_5_in_mask_boxed"] += int((f, tid) in boxed)
        # Points labelled with an id the masks do not map to a truth box count as stray too.
        r["stray"] += int((truth_of == -1).sum())
        r["stray_no_box"] += int(((truth_of != 0) & ~inside_any).sum())
    for group, truth in truth_ap.items():
        preds = [(b["frame"], b.get("score", 1.0), b) for t in pred for b in t["boxes"]
                 if ("vehicle" if t["class"] in VEHICLE else t["class"]) == group]
        r[f"{group}_ap3d_05"] = average_precision(truth, preds, 0.5) if pred else None
    text = json.dumps(r, indent=1)
    print(text)
    if out:
        bh.write_atomic(out, text.encode())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
