// SPDX-License-Identifier: MIT
// Motion state of a track from its points over time in the world frame (paper 3.3: "we first
// classify the motion state of the objects as static or dynamic based on the segmented points of
// each object track"; the rule is ours, the paper gives none).
//
// Rule: a static object's points, seen from a moving sensor, change with the viewpoint (the
// centroid of a parked car slides by up to half its length as the ego drives past), so centroids
// alone cannot tell a parked car from a slow one. Consecutive observed frames, however, see
// almost the same surfaces: a translation-only ICP between each frame's points and the previous
// observed frame's (world frame, farthest-point subsampled) measures the object's own motion
// between them. Chaining those translations gives the object's path; the track is dynamic when
// the path ever gets farther than `static_max_displacement_m` from its start. The per-step
// velocities are median-filtered first: a lone bad alignment (two sparse views across an
// occlusion gap with little in common) is a jump that no neighbouring step repeats.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/labels.hpp"

namespace zopp::boxes {

struct MotionConfig {
    double static_max_displacement_m = 0.8;  ///< path farther than this from its start: dynamic
    std::size_t icp_points = 64;             ///< FPS sample per frame for the ICP
    std::size_t icp_iterations = 10;
    double icp_max_pair_m = 0.5;      ///< nearest-neighbour pairs farther apart are not used
    double icp_keep_fraction = 0.7;   ///< trimmed ICP: the closest pairs used
    std::size_t icp_min_points = 10;  ///< sparser frames are left out of the ICP chain
    std::size_t step_median_half_window = 2;  ///< median filter of the ICP steps
};

struct MotionEstimate {
    core::MotionState state = core::MotionState::kStatic;
    double displacement_m = 0.0;  ///< largest distance of the chained path from its start
    bool single_frame = false;    ///< one frame: static by default
    bool sparse = false;          ///< fewer than two frames with icp_min_points: centroid rule
};

/// frames: per observed frame, the object's points in the world frame. view_slide_m: how far a
/// change of view can move a sparse track's centroid (half the class's typical length), used only
/// when fewer than two frames are dense enough for ICP.
[[nodiscard]] MotionEstimate classify_motion(std::span<const std::vector<Eigen::Vector3d>> frames,
                                             double view_slide_m,
                                             const MotionConfig& config);

}  // namespace zopp::boxes
