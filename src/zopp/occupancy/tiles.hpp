// SPDX-License-Identifier: MIT
// World tiles: the static world's surfels are grouped in kTileM x kTileM squares (world x, y,
// relative to the sequence's origin). A frame's decode reads the tiles its grid overlaps; the
// streamed reconstruction (stream.hpp) also accumulates and frees the world tile by tile.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/se3.hpp"

namespace zopp::occupancy::detail {

inline constexpr double kTileM = 8.0;

/// The tile index along one axis of a world coordinate (relative to the origin).
[[nodiscard]] inline std::int64_t tile_index(double coord_m) {
    return static_cast<std::int64_t>(std::floor(coord_m / kTileM));
}

/// One 64-bit key per tile; keys sort as (x, y) pairs.
[[nodiscard]] inline std::uint64_t tile_key(std::int64_t tx, std::int64_t ty) {
    return (static_cast<std::uint64_t>(tx + (std::int64_t{1} << 31)) << 32) |
           static_cast<std::uint64_t>(ty + (std::int64_t{1} << 31));
}

/// Tiles [x0, x1] x [y0, y1], inclusive.
struct TileRect {
    std::int64_t x0 = 0;
    std::int64_t x1 = -1;
    std::int64_t y0 = 0;
    std::int64_t y1 = -1;
};

/// The tiles that the grid's box, placed in the world by T_world_vehicle, overlaps (the box's
/// world-aligned bounds). origin: what world coordinates are relative to.
[[nodiscard]] TileRect grid_tiles(const core::GridSpec& spec,
                                  const Eigen::Vector3d& origin,
                                  const core::SE3& T_world_vehicle);

}  // namespace zopp::occupancy::detail
