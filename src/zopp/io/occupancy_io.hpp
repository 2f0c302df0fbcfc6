// SPDX-License-Identifier: MIT
// occupancy/NNNNNN.npz in the Occ3D layout (docs/formats.md): semantics, mask_lidar,
// mask_camera uint8 [X, Y, Z] and flow float32 [X, Y, Z, 2]. zopp adds grid_min_m, grid_max_m
// and voxel_m (float64), so a grid carries its own extent; Occ3D readers ignore extra keys.
#pragma once

#include <filesystem>

#include "zopp/core/occupancy_grid.hpp"
#include "zopp/io/npz.hpp"

namespace zopp::io {

/// Writes a grid atomically; level is the npz deflate level (see npz.hpp).
void write_occupancy(const std::filesystem::path& path,
                     const core::OccupancyGrid& grid,
                     int level = kNpzDefaultLevel);

/// Reads a grid. Without the zopp extent arrays (an Occ3D file from elsewhere) the grid takes
/// the default GridSpec, which must match the array shapes. Throws InputError on missing arrays,
/// wrong dtypes or shapes, and class ids outside the taxonomy.
[[nodiscard]] core::OccupancyGrid read_occupancy(const std::filesystem::path& path);

}  // namespace zopp::io
