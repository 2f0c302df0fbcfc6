// SPDX-License-Identifier: MIT
// Motion state of a track from its points over time in the world frame (paper 3.3: "we first
// classify the motion state of the objects as static or dynamic based on the segmented points of
// each object track"; the rule is ours, the paper gives none).
//
// Rule: a static object's points from all frames lie within the object, so along any direction
// the aggregated extent is at most the object's length; the largest single-frame extent is close
// to it whenever one frame sees the object whole, and a partial view moves the centroid by at
// most half the length. A moving object's aggregate is stretched by its displacement. So along
// the direction of the centroids' spread we compare the aggregated extent with the largest
// single-frame extent: their difference (the "spread") estimates the displacement, and the track
// is dynamic when it exceeds `static_max_spread_m`. Trimmed extents make single outlier points
// harmless.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/labels.hpp"

namespace zopp::boxes {

struct MotionConfig {
    double static_max_spread_m = 1.0;  ///< displacement above which a track is dynamic
    double trim_fraction = 0.03;       ///< dropped at each end of an extent (robustness)
    std::size_t trim_min_points = 20;  ///< frames with fewer points are not trimmed
};

struct MotionEstimate {
    core::MotionState state = core::MotionState::kStatic;
    double spread_m = 0.0;  ///< aggregated minus largest per-frame extent along `direction`
    Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
    bool single_frame = false;  ///< one frame: static by default
};

/// frames: per observed frame, the object's points in the world frame (BEV x, y used).
[[nodiscard]] MotionEstimate classify_motion(std::span<const std::vector<Eigen::Vector3d>> frames,
                                             const MotionConfig& config);

}  // namespace zopp::boxes
