#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Truth boxes -> SAM-Track-format masks: a perfect detector with box-shaped masks.

Usage: box_hull_masks.py SEQ OUT

SEQ is a zopp sequence with gt/boxes.json (e.g. `zopp convert --from nuscenes`). For every frame
and camera, each truth box's 8 corners (clipped to the camera's near plane) are projected, and
their convex hull is painted with the box's track id; where hulls overlap, a pixel shows the box
its ray enters first (a depth buffer of the boxes), as a perfect detector shows the nearest object. OUT gets
SAM-Track's own layout (docs/vision.md, import_format samtrack): OUT/<CAMERA>/NNNNN.png (8-bit
palette PNG, pixel = object id, 0 = background) and OUT/<CAMERA>/objects.json (id -> class name).
Run it through the pipeline with
  zopp run SEQ --out RUN --set vision.backend=import --set vision.import_path=OUT

Truth masks shaped like boxes, not like objects: they carry the ground and whatever else lies in
the box's image hull, as real SAM masks bleed at their lower edge (issue 17). Track ids must lie
in 1..255 (8-bit PNG). Cameras with lens distortion are refused (nuScenes images are
undistorted). Standard library and numpy only.
"""
import json
import os
import struct
import sys
import tempfile
import zlib

import numpy as np

NEAR_M = 0.1  # the near plane the hull is clipped to (points behind a camera do not project)


def fail(message):
    print(f"box_hull_masks: {message}", file=sys.stderr)
    sys.exit(1)


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def box_corners(center, size, heading):
    """The 8 corners (8 x 3) of an upright box in the frame of its centre (the vehicle frame)."""
    l, w, h = size
    c, s = np.cos(heading), np.sin(heading)
    corners = []
    for dx in (-0.5, 0.5):
        for dy in (-0.5, 0.5):
            for dz in (-0.5, 0.5):
                x, y = dx * l, dy * w
                corners.append([center[0] + c * x - s * y, center[1] + s * x + c * y,
                                center[2] + dz * h])
    return np.array(corners)


EDGES = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]


def clipped_points(corners_cam):
    """Corners in front of the near plane, plus the box edges' crossings of it."""
    pts = [p for p in corners_cam if p[2] >= NEAR_M]
    for a, b in EDGES:
        za, zb = corners_cam[a][2], corners_cam[b][2]
        if (za - NEAR_M) * (zb - NEAR_M) < 0:
            t = (NEAR_M - za) / (zb - za)
            pts.append(corners_cam[a] + t * (corners_cam[b] - corners_cam[a]))
    return np.array(pts)


def convex_hull(points):
    """Andrew's monotone chain; counter-clockwise in image axes."""
    pts = sorted(set(map(tuple, points)))
    if len(pts) < 3:
        return np.array(pts)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and np.cross(np.subtract(out[-1], out[-2]),
                                             np.subtract(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out
    return np.array(half(pts)[:-1] + half(reversed(pts))[:-1])


def hull_pixels(hull, w, h):
    """The pixels (u, v arrays) whose centre lies inside the convex polygon `hull` (pixel
    centres at integer coordinates, zopp's convention)."""
    none = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
    if len(hull) < 3:
        return none
    u0 = max(int(np.floor(hull[:, 0].min())), 0)
    u1 = min(int(np.ceil(hull[:, 0].max())), w - 1)
    v0 = max(int(np.floor(hull[:, 1].min())), 0)
    v1 = min(int(np.ceil(hull[:, 1].max())), h - 1)
    if u0 > u1 or v0 > v1:
        return none
    uu, vv = np.meshgrid(np.arange(u0, u1 + 1), np.arange(v0, v1 + 1))
    inside = np.ones(uu.shape, dtype=bool)
    for i in range(len(hull)):
        (ax, ay), (bx, by) = hull[i], hull[(i + 1) % len(hull)]
        inside &= (bx - ax) * (vv - ay) - (by - ay) * (uu - ax) >= 0
    return uu[inside], vv[inside]


def ray_box_depth(u, v, K, T_camera_vehicle, box, fallback):
    """Per pixel, the camera depth (z) at which its ray enters the box (slab test in the box's
    frame); `fallback` where rounding at the silhouette's edge makes the ray miss it."""
    fx, fy, cx, cy = K
    d_cam = np.stack([(u - cx) / fx, (v - cy) / fy, np.ones(len(u))], axis=1)
    R_vc = T_camera_vehicle[:3, :3].T  # camera -> vehicle rotation
    origin = -R_vc @ T_camera_vehicle[:3, 3]  # the camera centre in the vehicle frame
    c, s = np.cos(box["heading"]), np.sin(box["heading"])
    R_bv = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # vehicle -> box axes
    o = R_bv @ (origin - np.array(box["center"]))
    d = d_cam @ (R_bv @ R_vc).T
    half = np.array(box["size"]) / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (-half - o) / d
        t1 = (half - o) / d
    t_near = np.nanmax(np.minimum(t0, t1), axis=1)
    t_far = np.nanmin(np.maximum(t0, t1), axis=1)
    return np.where(t_near <= t_far, np.maximum(t_near, 0.0), fallback)


def camera_mask(camera, boxes):
    """One camera's mask: every pixel of a box's hull shows the box whose surface its ray meets
    first (a depth buffer of the boxes), as a perfect instance segmenter shows the nearest
    object. Ordering whole hulls by their centres' distance (the first version) painted a box
    with no LiDAR return over a visible one beside it at the same range."""
    w, h = camera["width"], camera["height"]
    fx, fy, cx, cy = camera["K"]
    T_camera_vehicle = np.linalg.inv(np.array(camera["T_vehicle_camera"]))
    image = np.zeros((h, w), dtype=np.uint8)
    depth = np.full((h, w), np.inf)
    for track_id, box in sorted(boxes, key=lambda b: b[0]):
        corners = box_corners(box["center"], box["size"], box["heading"])
        cam = corners @ T_camera_vehicle[:3, :3].T + T_camera_vehicle[:3, 3]
        centre = T_camera_vehicle[:3, :3] @ np.array(box["center"]) + T_camera_vehicle[:3, 3]
        pts = clipped_points(cam)
        if len(pts) < 3:
            continue
        uv = np.stack([fx * pts[:, 0] / pts[:, 2] + cx, fy * pts[:, 1] / pts[:, 2] + cy], axis=1)
        u, v = hull_pixels(convex_hull(uv), w, h)
        z = ray_box_depth(u, v, camera["K"], T_camera_vehicle, box, max(centre[2], NEAR_M))
        nearer = z < depth[v, u]  # ties: the lower track id, painted first
        depth[v[nearer], u[nearer]] = z[nearer]
        image[v[nearer], u[nearer]] = track_id
    return image


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(
        ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def palette_png(image):
    """An 8-bit palette PNG (colour type 3) whose indices are the pixel values."""
    h, w = image.shape
    palette = bytes((i * 53 % 256, i * 97 % 256, i * 151 % 256)[k] for i in range(256)
                    for k in range(3))
    rows = b"".join(b"\x00" + image[v].tobytes() for v in range(h))
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 3, 0, 0, 0))
            + png_chunk(b"PLTE", palette) + png_chunk(b"IDAT", zlib.compress(rows, 6))
            + png_chunk(b"IEND", b""))


def write_atomic(path, data):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp-")
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def boxes_by_frame(boxes_json, frames):
    by_frame = [[] for _ in range(frames)]
    classes = {}
    for track in boxes_json.get("tracks", []):
        tid = int(track["id"])
        if not 1 <= tid <= 255:
            fail(f"track id {tid} outside 1..255: an 8-bit SAM-Track mask cannot hold it")
        classes[tid] = track["class"]
        for box in track["boxes"]:
            if 0 <= box["frame"] < frames:
                by_frame[box["frame"]].append((tid, box))
    return by_frame, classes


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__, file=sys.stderr)
        return 0 if len(argv) == 2 else 1
    seq, out = argv[1], argv[2]
    info = load_json(os.path.join(seq, "sequence.json"))
    frames = int(load_json(os.path.join(seq, "poses.json")).get("frames", []).__len__())
    by_frame, classes = boxes_by_frame(load_json(os.path.join(seq, "gt", "boxes.json")), frames)
    for camera in info["cameras"]:
        if camera.get("distortion", {}).get("model", "none") != "none":
            fail(f"{seq}/sequence.json: camera {camera['name']} has lens distortion (unsupported)")
        folder = os.path.join(out, camera["name"])
        os.makedirs(folder, exist_ok=True)
        seen = set()
        for f in range(frames):
            image = camera_mask(camera, by_frame[f])
            seen.update(int(v) for v in np.unique(image) if v != 0)
            write_atomic(os.path.join(folder, f"{f:05d}.png"), palette_png(image))
        objects = {str(t): classes[t] for t in sorted(seen)}
        write_atomic(os.path.join(folder, "objects.json"), json.dumps(objects, indent=1).encode())
    print(f"box_hull_masks: wrote {out} ({frames} frames, {len(info['cameras'])} cameras)",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
