// SPDX-License-Identifier: MIT
// A per-frame semantic voxel grid in the Occ3D layout (docs/formats.md): arrays indexed
// [x][y][z] in C order, in the frame's vehicle frame.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace zopp::core {

/// Semantics values besides class ids (docs/formats.md).
inline constexpr std::uint8_t kOccFree = 0;
inline constexpr std::uint8_t kOccUnknownClass = 255;

/// The extent and resolution of a grid. Defaults are Occ3D's: 0.4 m over
/// [-40, 40] x [-40, 40] x [-1, 5.4] m, i.e. 200 x 200 x 16 voxels.
struct GridSpec {
    Eigen::Vector3d min_m{-40.0, -40.0, -1.0};
    Eigen::Vector3d max_m{40.0, 40.0, 5.4};
    double voxel_m = 0.4;

    /// Voxels along x, y, z (the extent divided by the voxel size, rounded to the nearest).
    [[nodiscard]] std::array<std::size_t, 3> dims() const;
    /// The voxel that contains point, if it is inside the grid.
    [[nodiscard]] std::optional<std::array<std::size_t, 3>> voxel_of(
        const Eigen::Vector3d& point) const;
    /// The centre of voxel (ix, iy, iz).
    [[nodiscard]] Eigen::Vector3d voxel_center(std::size_t ix,
                                               std::size_t iy,
                                               std::size_t iz) const;
};

/// The grid of a config that names its extent and voxel as min_x_m ... max_z_m and voxel_m (the
/// occupancy stage's and the synthetic truth's settings).
template <typename Config>
[[nodiscard]] GridSpec grid_spec_of(const Config& config) {
    GridSpec spec;
    spec.min_m = {config.min_x_m, config.min_y_m, config.min_z_m};
    spec.max_m = {config.max_x_m, config.max_y_m, config.max_z_m};
    spec.voxel_m = config.voxel_m;
    return spec;
}

struct OccupancyGrid {
    GridSpec spec;
    std::array<std::size_t, 3> dims{0, 0, 0};
    std::vector<std::uint8_t> semantics;    ///< kOccFree, a class id, or kOccUnknownClass
    std::vector<std::uint8_t> mask_lidar;   ///< 1 where observed by a LiDAR ray
    std::vector<std::uint8_t> mask_camera;  ///< 1 where visible from a camera
    std::vector<float> flow;                ///< [X, Y, Z, 2] velocity x, y in m/s

    /// An all-free grid with zero masks and flow.
    [[nodiscard]] static OccupancyGrid empty(const GridSpec& spec);

    [[nodiscard]] std::size_t num_voxels() const { return dims[0] * dims[1] * dims[2]; }
    /// Linear index of voxel (ix, iy, iz) in C order.
    [[nodiscard]] std::size_t index(std::size_t ix, std::size_t iy, std::size_t iz) const {
        return (ix * dims[1] + iy) * dims[2] + iz;
    }
};

}  // namespace zopp::core
