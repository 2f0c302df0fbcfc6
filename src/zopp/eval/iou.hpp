// SPDX-License-Identifier: MIT
// Rotated box overlap as the Waymo metrics define it (waymo-open-dataset metrics/iou.cc): the
// BEV intersection of the two rotated rectangles (convex polygon clipping) times the overlap
// along z, over the union of the volumes. No pitch or roll.
#pragma once

#include <array>

#include <Eigen/Core>

#include "zopp/core/box.hpp"

namespace zopp::eval {

/// The BEV footprint of a box, counter-clockwise.
[[nodiscard]] std::array<Eigen::Vector2d, 4> bev_footprint(const core::Box3& box);

/// Area of the intersection of two convex counter-clockwise polygons (Sutherland-Hodgman).
[[nodiscard]] double convex_intersection_area(const std::array<Eigen::Vector2d, 4>& a,
                                              const std::array<Eigen::Vector2d, 4>& b);

/// 3D IoU in [0, 1]. 0 if a side of either box is <= 1e-2 m or >= 1e6 m (Waymo's guards) or the
/// union is <= 1e-6.
[[nodiscard]] double iou_3d(const core::Box3& a, const core::Box3& b);

/// BEV IoU (the rotated rectangles only), with the same guards on length and width.
[[nodiscard]] double iou_bev(const core::Box3& a, const core::Box3& b);

/// Heading accuracy of a true positive, 1 - |d|/pi with d the heading difference wrapped to
/// [0, pi] (Waymo's ComputeHeadingAccuracy): 1 for the same heading, 0 for opposite ones.
[[nodiscard]] double heading_accuracy(double heading_a_rad, double heading_b_rad);

}  // namespace zopp::eval
