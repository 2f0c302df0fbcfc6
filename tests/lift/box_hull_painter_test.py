#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Known answers for scripts/box_hull_masks.py's depth-buffered painter (no data needed).

Usage: box_hull_painter_test.py SCRIPTS_DIR

One pinhole camera at the vehicle origin looking along +x (vehicle x forward, z up). Three
cases, each with the pixel whose answer is known:
- a small box A at 6 m in front of a large box B at 12 m: A's pixels show A, B shows around it;
- a long box L (a truck side, 2 m to 20 m along the ray, centre 11 m) and a short box S at 8 m
  that L's near part hides: the pixel through both shows L, though S's centre is nearer (the old
  painter, ordered by centre distance, drew S on top);
- the order of the input boxes does not change the image.
"""
import os
import sys

import numpy as np

sys.path.insert(0, sys.argv[1])
import box_hull_masks as bh  # noqa: E402

# Camera axes (x right, y down, z forward) in the vehicle frame: z_cam = x_veh, x_cam = -y_veh,
# y_cam = -z_veh.
T_vehicle_camera = [[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 0, 1]]
CAMERA = {"K": [100.0, 100.0, 100.0, 50.0], "T_vehicle_camera": T_vehicle_camera,
          "width": 201, "height": 101, "name": "CAM"}


def pixel_of(point_vehicle):
    """The nearest pixel (u, v) of a vehicle-frame point."""
    x, y, z = point_vehicle
    fx, fy, cx, cy = CAMERA["K"]
    return int(round(fx * -y / x + cx)), int(round(fy * -z / x + cy))


def box(center, size, heading=0.0):
    return {"center": list(center), "size": list(size), "heading": heading}


failures = []


def expect(name, got, want):
    if got != want:
        failures.append(f"{name}: got {got}, want {want}")


# Case 1: A (id 2) small and near, B (id 1) large and far, on the same axis.
boxes = [(1, box([12, 0, 0], [1, 6, 4])), (2, box([6, 0, 0], [1, 1, 1]))]
image = bh.camera_mask(CAMERA, boxes)
u, v = pixel_of([6, 0, 0])
expect("near box on the axis", int(image[v, u]), 2)
u, v = pixel_of([12, 2.0, 0])
expect("far box beside the near one", int(image[v, u]), 1)

# Case 2: L (id 3) from 2 to 20 m along x, 1.5 m left of the axis; S (id 4) at 8 m, behind L's
# near part as seen along the ray through both (S sits 3 m left at 8 m: the ray to it crosses
# L's face at y = 1.5 - 0.5 = 1.0 m, x = 8 m x 1.0 / 3.0 = 2.7 m, inside L's extent).
boxes = [(3, box([11, 1.5, 0], [18, 1, 3])), (4, box([8, 3, 0], [1, 1, 1]))]
image = bh.camera_mask(CAMERA, boxes)
u, v = pixel_of([8, 3, 0])
expect("long box's near end hides the short box", int(image[v, u]), 3)
expect("the short box's centre is nearer (what the old painter used)",
       bool(np.hypot(8, 3) < np.hypot(11, 1.5)), True)

# Case 3: the input order does not matter.
expect("order independent", bool(np.array_equal(image, bh.camera_mask(CAMERA, boxes[::-1]))),
       True)

if failures:
    sys.exit("box_hull_painter_test: " + "; ".join(failures))
print("box_hull_painter_test: 5 known answers hold")
