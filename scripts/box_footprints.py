#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Vehicle footprints box by box: where a truth-label run's boxes go wrong (docs/boxes.md,
"Session 7").

Usage: box_footprints.py SEQ RUN [--max-points N] [--min-points N] [--cluster-gap M]

SEQ: a zopp sequence with gt/boxes.json and gt/points/ (the truth labels); RUN: the boxes stage
run on those labels (boxes.labels=truth, as scripts/boxes_real_bench.sh runs it), whose track ids
are the truth's instance ids. Every truth vehicle box (car, truck, bus, other_vehicle) with
num_points in [min, max) is listed by range with: its aspect (the angle between its length and
the line of sight, 0 = end-on, 90 = broadside); where its labelled returns lie in its own frame
(x as a fraction of the length, y of the width: +-0.5 are the faces) and where the sensor is
(which faces it sees); the prediction of the same track and frame (motion, centre offset along
and across the line of sight, yaw error mod 180, sizes, BEV IoU), or MISSING; "kept": how many
of the box's labelled returns the boxes stage's per-frame largest cluster keeps (clusters.cpp,
re-done here: 8-connected BEV cells of --cluster-gap m, default 1.0, the stage's
boxes.cluster_gap_m). Last, the medians, and the boxes whose centre is more than 2 m off or that
have no prediction, each with why (few returns, returns dropped by the cluster, moving).
Boxes are in each frame's vehicle frame; the sensor is the mean of the LiDARs' origins.
Standard library and numpy only.
"""
import json
import math
import sys

import numpy as np

VEHICLES = {"car", "truck", "bus", "other_vehicle"}


def fail(msg):
    print(f"box_footprints: {msg}", file=sys.stderr)
    sys.exit(1)


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def corners(b):
    (cx, cy), (l, w), h = b["center"][:2], b["size"][:2], b["heading"]
    c, s = math.cos(h), math.sin(h)
    return [(cx + c * x - s * y, cy + s * x + c * y)
            for x, y in ((l / 2, w / 2), (-l / 2, w / 2), (-l / 2, -w / 2), (l / 2, -w / 2))]


def clip(poly, edge_poly):
    """Sutherland-Hodgman: poly clipped by a convex counter-clockwise polygon."""
    def inside(p, a, b):
        return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0

    def cross(p, q, a, b):
        den = (p[0] - q[0]) * (a[1] - b[1]) - (p[1] - q[1]) * (a[0] - b[0])
        if abs(den) < 1e-12:
            return q
        t = ((p[0] - a[0]) * (a[1] - b[1]) - (p[1] - a[1]) * (a[0] - b[0])) / den
        return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))

    out = poly
    for i in range(len(edge_poly)):
        a, b = edge_poly[i], edge_poly[(i + 1) % len(edge_poly)]
        src, out = out, []
        for j, e in enumerate(src):
            s = src[j - 1]
            if inside(e, a, b):
                if not inside(s, a, b):
                    out.append(cross(s, e, a, b))
                out.append(e)
            elif inside(s, a, b):
                out.append(cross(s, e, a, b))
        if not out:
            break
    return out


def area(p):
    return 0.5 * abs(sum(p[i][0] * p[(i + 1) % len(p)][1] - p[(i + 1) % len(p)][0] * p[i][1]
                         for i in range(len(p))))


def bev_iou(g, p):
    a, b = corners(g), corners(p)
    i = clip(a, b)
    inter = area(i) if len(i) >= 3 else 0.0
    return inter / (area(a) + area(b) - inter)


def largest_cluster_size(xy, gap_m):
    """Points kept by clusters.cpp's largest_cluster: all when < 5, else the largest 8-connected
    group of occupied gap_m cells (ties: the group holding the lowest cell)."""
    if len(xy) < 5 or gap_m <= 0.0:
        return len(xy)
    cells = [(math.floor(x / gap_m), math.floor(y / gap_m)) for x, y in xy]
    unique = sorted(set(cells))
    index = {c: i for i, c in enumerate(unique)}
    parent = list(range(len(unique)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, (cx, cy) in enumerate(unique):
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                j = index.get((cx + dx, cy + dy))
                if j is not None:
                    a, b = find(i), find(j)
                    if a != b:
                        parent[max(a, b)] = min(a, b)
    count = [0] * len(unique)
    for c in cells:
        count[find(index[c])] += 1
    return max(count)


def frame_points(seq, lidars, frame, cache):
    if frame not in cache:
        try:
            xyz = np.concatenate([
                np.fromfile(f"{seq}/frames/{frame:06d}/lidar_{n}.bin", dtype="<f4").reshape(-1, 4)
                for n in lidars])[:, :3]
            labels = np.fromfile(f"{seq}/gt/points/{frame:06d}.bin", dtype="<u4").reshape(-1, 2)
        except (OSError, ValueError) as e:
            fail(f"{seq}, frame {frame}: {e}")
        if len(labels) != len(xyz):
            fail(f"{seq}/gt/points/{frame:06d}.bin: {len(labels)} labels for {len(xyz)} points")
        cache[frame] = (xyz, labels[:, 1])
    return cache[frame]


def print_far(far, gap):
    """The boxes with no prediction or a centre more than 2 m off, and what they have in common:
    few returns (under 4, boxes.min_fit_points: the prior around the centroid; a static track's
    count is its aggregate's, every frame's truth returns), returns the cluster drops, motion."""
    missing = [f for f in far if f[8] is None]
    print(f"\n{len(far)} more than 2 m off or missing ({len(missing)} missing, "
          f"{len(far) - len(missing)} misplaced); cluster cells {gap:g} m:")
    for tid, frame, cls, n, kept, rng, aspect, total, p in sorted(far, key=lambda f: f[:2]):
        why = []
        # A static track is fitted once to its aggregate (every frame's returns), a dynamic one
        # frame by frame.
        static = p is not None and p[0] == "static"
        if (total if static else n) < 4:
            why.append("few-point fit")
        elif static:
            why.append(f"static aggregate of {total}")
        if kept < n:
            why.append(f"cluster keeps {kept} of {n}")
        text = "MISSING" if p is None else (f"{p[0]:<7} along {p[1]:+6.2f} across {p[2]:+6.2f} "
                                            f"length {p[3]:+5.2f} width {p[4]:+5.2f}")
        print(f"  {tid:>5} fr {frame:>3} {cls:<13} {n:>3} returns, range {rng:5.1f} m, aspect "
              f"{aspect:3.0f}: {text}{'; ' + ', '.join(why) if why else ''}")


def main(argv):
    args, lo, hi, gap = [], 0, 50, 1.0
    i = 1
    while i < len(argv):
        if argv[i] in ("--max-points", "--min-points", "--cluster-gap") and i + 1 < len(argv):
            try:
                v = float(argv[i + 1]) if argv[i] == "--cluster-gap" else int(argv[i + 1])
            except ValueError:
                fail(f"{argv[i]}: not a number: {argv[i + 1]}")
            if argv[i] == "--cluster-gap":
                gap = v
            else:
                lo, hi = (lo, v) if argv[i] == "--max-points" else (v, hi)
            i += 2
        elif argv[i] in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            args.append(argv[i])
            i += 1
    if len(args) != 2:
        fail("usage: box_footprints.py SEQ RUN [--max-points N] [--min-points N] "
             "[--cluster-gap M]")
    seq, run = args
    info = load_json(f"{seq}/sequence.json")
    lidars = [l["name"] for l in info["lidars"]]
    sensor = np.mean([np.array(l["T_vehicle_lidar"])[:2, 3] for l in info["lidars"]], axis=0)
    truth = load_json(f"{seq}/gt/boxes.json")
    pred = {(t["id"], b["frame"]): (t.get("motion", "?"), b)
            for t in load_json(f"{run}/boxes.json")["tracks"] for b in t["boxes"]}
    rows, far, cache = [], [], {}
    for t in truth["tracks"]:
        if t["class"] not in VEHICLES:
            continue
        for g in t["boxes"]:
            if not lo <= g.get("num_points", 0) < hi or g.get("num_points", 0) == 0:
                continue
            xyz, ids = frame_points(seq, lidars, g["frame"], cache)
            q = xyz[ids == t["id"]]
            c = np.array(g["center"][:2])
            h, (l, w) = g["heading"], g["size"][:2]
            u, v = np.array([math.cos(h), math.sin(h)]), np.array([-math.sin(h), math.cos(h)])
            los = c - sensor
            rng = float(np.linalg.norm(los))
            aspect = abs(math.degrees(math.remainder(h - math.atan2(los[1], los[0]), math.pi)))
            d = q[:, :2] - c
            seen = (f"x/L {np.min(d @ u) / l:+.2f}..{np.max(d @ u) / l:+.2f} "
                    f"y/W {np.min(d @ v) / w:+.2f}..{np.max(d @ v) / w:+.2f}"
                    if len(q) else "no labelled returns")
            sl = (sensor - c) @ u, (sensor - c) @ v
            kept = largest_cluster_size(q[:, :2], gap)
            head = (f"{t['id']:>5} {g['frame']:>3} {t['class'][:6]:>6} {len(q):>4} {kept:>4} "
                    f"{rng:6.1f} {aspect:4.0f} sensor({sl[0]:+5.0f},{sl[1]:+5.0f}) {seen:<32} |")
            total = sum(b.get("num_points", 0) for b in t["boxes"])
            key = (t["id"], g["frame"], t["class"], len(q), kept, rng, aspect, total)
            if (t["id"], g["frame"]) not in pred:
                rows.append((rng, head + " MISSING", None))
                far.append(key + (None,))
                continue
            motion, p = pred[(t["id"], g["frame"])]
            off = np.array(p["center"][:2]) - c
            along, across = off @ (los / rng), off @ np.array([-los[1], los[0]]) / rng
            dyaw = math.degrees(math.remainder(p["heading"] - h, math.pi))
            iou = bev_iou(g, p)
            rows.append((rng, head + f" {motion[:7]:>7} {along:+6.2f} {across:+6.2f} {dyaw:+6.1f} "
                         f"{l:5.2f}x{w:4.2f} {p['size'][0]:5.2f}x{p['size'][1]:4.2f} {iou:5.2f}",
                         (along, across, abs(dyaw), p["size"][0] - l, p["size"][1] - w, iou)))
            if math.hypot(along, across) > 2.0:
                far.append(key + ((motion, along, across, p["size"][0] - l, p["size"][1] - w),))
    print(f"{'track':>5} {'fr':>3} {'class':>6} {'pts':>4} {'kept':>4} {'range':>6} {'asp':>4} "
          f"{'sensor (box frame)':<18} {'returns in the truth box':<32} | {'motion':>7} "
          f"{'along':>6} {'across':>6} {'dyaw':>6} {'truth LxW':>10} {'pred LxW':>10} {'iou':>5}")
    for _, line, _ in sorted(rows, key=lambda r: r[0]):
        print(line)
    m = np.array([r[2] for r in rows if r[2] is not None])
    if len(m):
        med = np.median(m, axis=0)
        print(f"{len(m)} matched of {len(rows)}: median along {med[0]:+.2f} across {med[1]:+.2f} "
              f"length {med[3]:+.2f} width {med[4]:+.2f} m; yaw > 30 deg {np.mean(m[:, 2] > 30):.0%},"
              f" BEV IoU > 0.7 {np.mean(m[:, 5] > 0.7):.0%}, > 0.5 {np.mean(m[:, 5] > 0.5):.0%}")
    print_far(far, gap)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
