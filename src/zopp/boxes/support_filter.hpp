// SPDX-License-Identifier: MIT
// The multi-frame support filter of a static aggregate (BoxesConfig::support_*). Pure.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/interpret.hpp"

namespace zopp::boxes::detail {

// Points of voxels (world frame, side support_voxel_m) that at least support_min_frames frames
// hit. Mislabelled returns (a mask bleeding onto the road beside a car, or onto its neighbour)
// come from a frame or two at a place; the object's own surface is hit from frame to frame.
// Left as it is when the track has fewer frames than twice the minimum, or when the filter would
// keep less than half the points (a far object whose sparse returns rarely hit a voxel twice).
void supported_points(std::span<const std::vector<Eigen::Vector3d>> world,
                      const BoxesConfig& config,
                      std::vector<Eigen::Vector3d>& all,
                      BoxesCounts& counts,
                      Scratch& s);

}  // namespace zopp::boxes::detail
