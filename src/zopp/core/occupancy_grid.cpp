// SPDX-License-Identifier: MIT
#include "zopp/core/occupancy_grid.hpp"

#include <cmath>

namespace zopp::core {

std::array<std::size_t, 3> GridSpec::dims() const {
    std::array<std::size_t, 3> n{};
    for (int axis = 0; axis < 3; ++axis) {
        const double voxels = std::round((max_m[axis] - min_m[axis]) / voxel_m);
        n[static_cast<std::size_t>(axis)] = voxels > 0.0 ? static_cast<std::size_t>(voxels) : 0;
    }
    return n;
}

std::optional<std::array<std::size_t, 3>> GridSpec::voxel_of(const Eigen::Vector3d& point) const {
    const std::array<std::size_t, 3> n = dims();
    std::array<std::size_t, 3> voxel{};
    for (int axis = 0; axis < 3; ++axis) {
        const double cell = std::floor((point[axis] - min_m[axis]) / voxel_m);
        if (!(cell >= 0.0) || cell >= static_cast<double>(n[static_cast<std::size_t>(axis)])) {
            return std::nullopt;  // outside, or NaN
        }
        voxel[static_cast<std::size_t>(axis)] = static_cast<std::size_t>(cell);
    }
    return voxel;
}

Eigen::Vector3d GridSpec::voxel_center(std::size_t ix, std::size_t iy, std::size_t iz) const {
    return min_m + voxel_m * Eigen::Vector3d(static_cast<double>(ix) + 0.5,
                                             static_cast<double>(iy) + 0.5,
                                             static_cast<double>(iz) + 0.5);
}

OccupancyGrid OccupancyGrid::empty(const GridSpec& spec) {
    OccupancyGrid grid;
    grid.spec = spec;
    grid.dims = spec.dims();
    const std::size_t n = grid.num_voxels();
    grid.semantics.assign(n, kOccFree);
    grid.mask_lidar.assign(n, 0);
    grid.mask_camera.assign(n, 0);
    grid.flow.assign(n * 2, 0.0F);
    return grid;
}

}  // namespace zopp::core
