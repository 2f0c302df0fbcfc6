// SPDX-License-Identifier: MIT
// The per-instance steps of lift_points: the ground under the masks, DBSCAN, the size and
// depth-gap filters.
#pragma once

#include <span>

#include "zopp/lift/lift_workspace.hpp"

namespace zopp::lift {

// The ground under the masks, then DBSCAN and the size filter per instance, over the points of
// all cameras with that global id.
void filter_instances(std::span<const core::PointXYZI> points,
                      std::span<const LiftCamera> cameras,
                      const LiftConfig& config,
                      LiftCounts& counts,
                      LiftWorkspace::Buffers& ws);

}  // namespace zopp::lift
