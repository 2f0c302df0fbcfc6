// SPDX-License-Identifier: MIT
// A top-down slice of an occupancy grid: each column shows the class of its highest occupied
// voxel (free columns dark), camera-invisible columns dimmed, moving voxels ringed.
#pragma once

#include "zopp/core/image.hpp"
#include "zopp/core/occupancy_grid.hpp"

namespace zopp::render {

[[nodiscard]] core::Image8 draw_occupancy_top_down(const core::OccupancyGrid& grid,
                                                   int pixels_per_voxel = 3);

}  // namespace zopp::render
