// SPDX-License-Identifier: MIT
// The steps of build_ground_model (ground_model.hpp) on a grid of per-cell heights (NaN = empty),
// exposed for their tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace zopp::ground {

/// Drops (sets NaN) each candidate more than `depth_m` below the median of its non-empty 8
/// neighbours, where it has at least 3: an isolated pit (multipath, a return below the road).
void drop_pits(std::vector<float>& z, std::size_t nx, std::size_t ny, double depth_m);

/// The slope-limited lower envelope: min over non-empty cells d of z(d) + slope * dist(c, d),
/// with the 8-neighbour chamfer distance in cells times cell_m (exact for that metric: two
/// raster passes; it exceeds the Euclidean distance by at most 8 %). +inf where no cell is set.
[[nodiscard]] std::vector<float> lower_envelope(std::span<const float> z,
                                                std::size_t nx,
                                                std::size_t ny,
                                                double slope_per_cell_m);

/// The spread of a filled height, three independent errors (session 8, docs/boxes.md "Session 8:
/// the bottom between the plane and the beams"): how badly one plane fits the window's kept
/// cells (their RMS residual: a road ring mixed with verges or hedge feet a metre up gives tens
/// of centimetres, a road alone a few), the plane's error where it fits (plane_sd_m) and a
/// grade change (grade_sd, rise over run) over the distance from the kept cells' centroid, where
/// the fitted plane is its mean height, to the cell: an extrapolation, past a sensor's last road
/// ring, grows with it; a window whose cells surround the cell barely carries it.
struct PlaneSpread {
    double cell_m = 1.0;
    double plane_sd_m = 0.05;
    double grade_sd = 0.0;
};

/// Fills every cell from the least-squares plane z = a + b x + c y of the kept cells (z finite
/// where keep is 1) in the smallest square window (half-width 1, 2, 4, ... cells) holding at
/// least min_cells of them; the plane's grade is clamped to max_grade (rise per cell). Cells no
/// window reaches stay NaN only when no cell is kept. radius_cells (empty, or one per cell)
/// receives each cell's window half-width in cells, capped at 255 (0 where none fits): how far
/// from the cell the evidence of its height lies. sd_cm (the same) receives the height's spread
/// (PlaneSpread), in centimetres rounded up, capped at 255.
[[nodiscard]] std::vector<float> fill_planes(std::span<const float> z,
                                             std::span<const std::uint8_t> keep,
                                             std::size_t nx,
                                             std::size_t ny,
                                             std::size_t min_cells,
                                             double max_grade,
                                             std::span<std::uint8_t> radius_cells = {},
                                             std::span<std::uint8_t> sd_cm = {},
                                             const PlaneSpread& spread = {});

}  // namespace zopp::ground
