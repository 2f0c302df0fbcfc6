// SPDX-License-Identifier: MIT
// The local ground under an object (paper 3.3: box centre and height "from the points"; the
// ground fixes the bottom of objects standing on it, whose lowest parts LiDAR rarely sees):
// a coarse grid of the lowest non-object return per cell, in one frame's vehicle frame.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"

namespace zopp::boxes {

struct GroundConfig {
    double cell_m = 1.0;          ///< grid cell
    double half_extent_m = 80.0;  ///< the grid covers [-half, half]^2 around the vehicle
    double max_height_m = 3.0;    ///< returns above this (vehicle frame) are never ground
};

/// Lowest z per cell of the points that belong to no instance and no thing class.
struct GroundGrid {
    double cell_m = 1.0;
    double half_extent_m = 0.0;
    std::size_t cells = 0;     ///< per side
    std::vector<float> min_z;  ///< cells x cells, NaN where empty

    [[nodiscard]] bool empty() const { return min_z.empty(); }
    /// Median of the non-empty cells' lowest z in the square [x0, x1] x [y0, y1]; nullopt if
    /// none. `scratch` is reused.
    [[nodiscard]] std::optional<double> median_height(
        double x0, double y0, double x1, double y1, std::vector<float>& scratch) const;
};

/// labels may be empty (every point is then a ground candidate) or match points one to one.
[[nodiscard]] GroundGrid build_ground_grid(std::span<const core::PointXYZI> points,
                                           std::span<const core::PointLabel> labels,
                                           const GroundConfig& config);

}  // namespace zopp::boxes
