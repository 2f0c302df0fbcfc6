// SPDX-License-Identifier: MIT
// A local ground surface from one frame's LiDAR (or several frames fused into one frame), valid at
// every range. Paper 3.3 places a box's bottom on the ground its lowest parts stand on; LiDAR
// rarely sees that ground next to an object (the object shadows it) and the cells around it hold
// walls, hedges or parked cars. The model (docs/lift.md "Ground model"):
//  1. per cell, the lowest return that belongs to no object (a ground candidate);
//  2. pits (a candidate far below all its neighbours: multipath, noise) are dropped;
//  3. a slope-limited lower envelope: E(c) = min over cells d of z(d) + max_slope * |c - d|.
//     Terrain whose grade stays under max_slope is its own envelope, so its cells are kept;
//     a wall's, hedge's or car's lowest return lies above the cone from the road beside it and
//     is rejected (z(c) - E(c) > inlier_tol_m);
//  4. every cell, observed or not, gets the least-squares plane of the kept cells in the
//     smallest window around it that holds enough of them (windows double), its grade clamped
//     to max_slope: a smooth fill into shadows and beyond the last ring.
// Heights are in the frame of the input points (the vehicle frame for one frame's LiDAR).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"

namespace zopp::ground {

struct GroundConfig {
    /// Cell side. Small enough that a road's grade changes a cell's height by less than
    /// inlier_tol_m (0.15 grade x 1 m = 0.15 m), large enough that a mid-range ring of a 32-beam
    /// sensor (0.3-0.5 m apart at 15-20 m) puts a return in most cells.
    double cell_m = 1.0;
    /// Returns farther than this (horizontally, from the frame origin) are ignored: beyond the
    /// longest-range automotive LiDARs (AV2's VLP-32C pair reach 200 m).
    double max_range_m = 250.0;
    /// Steepest ground grade (rise over run) the surface follows: public roads stay under
    /// 10-15 % (ramps and steep urban streets reach about 15 %); the vehicle frame adds the
    /// body's pitch against the road (a few degrees). A wall or hedge is far steeper.
    double max_slope = 0.15;
    /// A candidate this far above the envelope is not ground: road roughness, LiDAR range noise
    /// (2-3 cm) and a kerb's step (0.10-0.15 m) stay under it; a hedge's or car's lowest return
    /// (0.3 m and more) does not.
    double inlier_tol_m = 0.15;
    /// Kept cells a window needs to fit a plane (3 fix a plane; 6 tolerate one bad cell).
    std::size_t fit_min_cells = 6;
    /// The ground at a place counts as seen when the plane there came from kept cells within
    /// this (the fill window's half-width): a car's footprint and its shadow span a few metres;
    /// a plane carried farther (past a 32-beam sensor's last road ring, 40 m and more out) is
    /// an extrapolation: a grade change of 2 % over 16 m misses the road by 0.3 m.
    double seen_radius_m = 8.0;
    /// The spread of a filled height (surface_fit.hpp PlaneSpread, session 8): the plane's error
    /// where it fits its cells (2-3 cm range noise and a few of road roughness), and per metre
    /// from its cells' centroid an assumed grade change, rise over run. 0 by default: what the
    /// log shows of the plane is its cells' residual; a 2 % grade prior brings more far bottoms
    /// down on real logs but costs the planar synthetic roads (docs/boxes.md, "Session 8: the
    /// bottom between the plane and the beams").
    double plane_sd_m = 0.05;
    double grade_sd = 0.0;
};

struct GroundModel {
    double cell_m = 1.0;
    double x0_m = 0.0;  ///< corner of cell (0, 0)
    double y0_m = 0.0;
    std::size_t nx = 0;  ///< cells along x
    std::size_t ny = 0;
    std::vector<float> height_m;     ///< nx * ny (row y-major), finite wherever a cell exists
    std::vector<std::uint8_t> kept;  ///< 1 where the cell held an accepted ground return
    std::vector<float> candidate_m;  ///< the cell's lowest return (NaN where none)
    /// Half-width (cells) of the window whose kept cells gave the cell's height (step 4): 1-2
    /// where the ground was seen around the cell, 16 and more where its height is a plane
    /// extrapolated from far away (past the last ring, into a wide shadow).
    std::vector<std::uint8_t> fill_radius_cells;
    /// The spread of the cell's height (cm, rounded up, capped at 255; surface_fit.hpp
    /// PlaneSpread): a few where the road was seen around the cell, tens where a road ring and
    /// verges a metre up were mixed or the plane was carried far past its cells.
    std::vector<std::uint8_t> fill_sd_cm;

    [[nodiscard]] bool empty() const { return height_m.empty(); }
    /// The ground height under (x, y), bilinear between cell centres; outside the grid, the
    /// nearest edge's height. 0 when the model is empty (no ground return at all).
    [[nodiscard]] double ground_height_m(double x_m, double y_m) const;
    /// z minus the ground height under (x, y).
    [[nodiscard]] double height_above_ground_m(double x_m, double y_m, double z_m) const {
        return z_m - ground_height_m(x_m, y_m);
    }
    /// How far (m) from (x, y) the ground evidence of its height lies: the fill window's
    /// half-width at the cell holding (x, y) (the nearest edge cell outside the grid); +infinity
    /// when the model is empty.
    [[nodiscard]] double evidence_radius_m(double x_m, double y_m) const;
    /// The spread (m) of ground_height_m(x, y) (fill_sd_cm at the cell holding (x, y), or the
    /// nearest edge cell); +infinity when not kept.
    [[nodiscard]] double height_sd_m(double x_m, double y_m) const;
    /// Number of cells that held accepted ground returns.
    [[nodiscard]] std::size_t kept_cells() const;
};

/// Builds the ground from points; exclude (empty, or one per point) marks points that are never
/// ground candidates (object points). Non-finite points are skipped.
[[nodiscard]] GroundModel build_ground_model(std::span<const core::PointXYZI> points,
                                             const GroundConfig& config,
                                             std::span<const std::uint8_t> exclude = {});

/// The same with labels (empty, or one per point): points with an instance id or a thing class
/// are excluded.
[[nodiscard]] GroundModel build_ground_model(std::span<const core::PointXYZI> points,
                                             std::span<const core::PointLabel> labels,
                                             const GroundConfig& config);

}  // namespace zopp::ground
