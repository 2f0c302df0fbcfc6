// SPDX-License-Identifier: MIT
// Returns below the road (ghosts). A beam reflected by a wet road, a car's body or a glass
// front comes back late and is placed along the beam beyond the reflector, metres below the
// road (nuScenes seq11: lone returns 5-11 m below it at 12-28 m range, labelled noise). One
// left among the ground candidates pulls the slope-limited lower envelope down by up to
// max_slope per cell for tens of metres (two of the 11 frames came out with their ground at
// -6.6 m), and the 3 x 3 pit test misses it where it has fewer than 3 neighbours (beside a
// wall, between sparse rings). A road, though, rises or falls by at most max_slope per metre
// from the road near the sensor, which every frame sees densely: a candidate farther below that
// cone is not ground. Pure.
#pragma once

#include <cstddef>
#include <vector>

namespace zopp::ground {

struct GhostCone {
    double x0_m = 0.0, y0_m = 0.0, cell_m = 1.0;  ///< the grid (cell (0, 0)'s corner, side)
    double max_slope = 0.15;                      ///< GroundConfig::max_slope
    double tol_m = 0.15;                          ///< GroundConfig::inlier_tol_m
};

/// The near road's height: the 0.25 quantile of the candidates of the cells within
/// kNearRange_m of the origin (the lower quarter: kerbs, cars and walls only raise a cell's
/// lowest return). NaN with no candidate there.
[[nodiscard]] double near_road_height(const std::vector<float>& z,
                                      std::size_t nx,
                                      std::size_t ny,
                                      const GhostCone& cone);

/// Drops (NaN) each candidate more than 2 tol + max_slope x range below the near road's height.
void drop_ghosts(std::vector<float>& z, std::size_t nx, std::size_t ny, const GhostCone& cone);

}  // namespace zopp::ground
