// SPDX-License-Identifier: MIT
// The per-frame largest-cluster filter of a track's points: mislabelled returns elsewhere in the
// scene (mask bleeding, wrong associations) are scattered and small, the object itself is one
// dense blob. Pure.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/interpret.hpp"

namespace zopp::boxes::detail {

/// The points of the largest 8-connected group of occupied BEV cells of size gap_m (ties: the
/// group of the lowest cell). Deterministic; all points when there are fewer than 5.
void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s);

// Per frame, only the largest cluster is kept (BEV cells of cluster_gap_m joined by
// 8-connectivity). Empty frames go.
TrackPoints clustered(const TrackPoints& track,
                      std::span<const FrameContext> frames,
                      const BoxesConfig& config,
                      BoxesCounts& counts);

}  // namespace zopp::boxes::detail
