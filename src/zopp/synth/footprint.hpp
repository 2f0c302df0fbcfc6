// SPDX-License-Identifier: MIT
// 2D footprints of the synthetic world's objects: the rectangles an object covers on the ground,
// and the overlap tests that keep objects apart from each other and from the ego's drive.
// Internal to the world generator (zopp::synth::detail).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "zopp/synth/trajectory.hpp"

namespace zopp::synth::detail {

struct Rect {
    Eigen::Vector2d center;
    double half_length;
    double half_width;
    double c;
    double s;
    double radius;  ///< of the circumscribed circle, for a cheap first test
};

Rect make_rect(const Pose2& pose, double half_length, double half_width);

/// Separating axis test on the four edge normals.
bool overlap(const Rect& a, const Rect& b);

/// The rectangles an object covers: one if it is static, one per frame if it moves.
using Footprint = std::vector<Rect>;

/// A footprint with the bounding rectangle of all its frames, to skip far pairs cheaply (the
/// generation stays fast for long sequences with thousands of objects).
struct Taken {
    Footprint rects;
    Eigen::Vector2d lo;
    Eigen::Vector2d hi;
};

Taken with_bounds(Footprint rects);

/// Whether two footprints overlap in any frame. max_closing_m bounds how much the gap between
/// two objects can shrink from one frame to the next, so frames where they are far apart are
/// skipped in strides (long sequences stay fast).
bool overlap(const Footprint& a, const Footprint& b, double max_closing_m);

}  // namespace zopp::synth::detail
