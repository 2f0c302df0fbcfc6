// SPDX-License-Identifier: MIT
#include "zopp/ground/ground_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "zopp/core/taxonomy.hpp"
#include "zopp/ground/ghosts.hpp"
#include "zopp/ground/surface_fit.hpp"

namespace zopp::ground {

double GroundModel::ground_height_m(double x_m, double y_m) const {
    if (empty()) return 0.0;
    // Continuous cell coordinates of the cell centres, clamped to the grid: outside it, the
    // nearest edge's height.
    const double fx = std::clamp((x_m - x0_m) / cell_m - 0.5, 0.0, static_cast<double>(nx - 1));
    const double fy = std::clamp((y_m - y0_m) / cell_m - 0.5, 0.0, static_cast<double>(ny - 1));
    const auto i = static_cast<std::size_t>(fx);
    const auto j = static_cast<std::size_t>(fy);
    const std::size_t i1 = std::min(i + 1, nx - 1);
    const std::size_t j1 = std::min(j + 1, ny - 1);
    const double tx = fx - static_cast<double>(i);
    const double ty = fy - static_cast<double>(j);
    auto h = [&](std::size_t a, std::size_t b) {
        return static_cast<double>(height_m[b * nx + a]);
    };
    return (1.0 - ty) * ((1.0 - tx) * h(i, j) + tx * h(i1, j)) +
           ty * ((1.0 - tx) * h(i, j1) + tx * h(i1, j1));
}

double GroundModel::evidence_radius_m(double x_m, double y_m) const {
    if (empty() || fill_radius_cells.size() != height_m.size())
        return std::numeric_limits<double>::infinity();
    const double fx = std::clamp((x_m - x0_m) / cell_m, 0.0, static_cast<double>(nx - 1));
    const double fy = std::clamp((y_m - y0_m) / cell_m, 0.0, static_cast<double>(ny - 1));
    const std::uint8_t r =
        fill_radius_cells[static_cast<std::size_t>(fy) * nx + static_cast<std::size_t>(fx)];
    return r == 0 ? std::numeric_limits<double>::infinity() : static_cast<double>(r) * cell_m;
}

double GroundModel::height_sd_m(double x_m, double y_m) const {
    if (empty() || fill_sd_cm.size() != height_m.size())
        return std::numeric_limits<double>::infinity();
    const double fx = std::clamp((x_m - x0_m) / cell_m, 0.0, static_cast<double>(nx - 1));
    const double fy = std::clamp((y_m - y0_m) / cell_m, 0.0, static_cast<double>(ny - 1));
    return 0.01 * static_cast<double>(
                      fill_sd_cm[static_cast<std::size_t>(fy) * nx + static_cast<std::size_t>(fx)]);
}

std::size_t GroundModel::kept_cells() const {
    return static_cast<std::size_t>(std::count(kept.begin(), kept.end(), std::uint8_t{1}));
}

namespace {

bool usable(const core::PointXYZI& p, double max_range_m) {
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    return finite && std::hypot(p.x, p.y) <= max_range_m;
}

// The grid over the usable points' bounding box, one cell of margin, and each cell's lowest
// return.
GroundModel candidate_grid(std::span<const core::PointXYZI> points,
                           const GroundConfig& config,
                           std::span<const std::uint8_t> exclude) {
    GroundModel g;
    g.cell_m = config.cell_m;
    double lo_x = std::numeric_limits<double>::infinity();
    double lo_y = lo_x;
    double hi_x = -lo_x;
    double hi_y = -lo_x;
    auto candidate = [&](std::size_t k) {
        return (exclude.empty() || exclude[k] == 0) && usable(points[k], config.max_range_m);
    };
    for (std::size_t k = 0; k < points.size(); ++k) {
        if (!candidate(k)) continue;
        lo_x = std::min(lo_x, static_cast<double>(points[k].x));
        lo_y = std::min(lo_y, static_cast<double>(points[k].y));
        hi_x = std::max(hi_x, static_cast<double>(points[k].x));
        hi_y = std::max(hi_y, static_cast<double>(points[k].y));
    }
    if (!(lo_x <= hi_x)) return g;  // no candidate: an empty model
    g.x0_m = (std::floor(lo_x / g.cell_m) - 1.0) * g.cell_m;
    g.y0_m = (std::floor(lo_y / g.cell_m) - 1.0) * g.cell_m;
    g.nx = static_cast<std::size_t>(std::floor((hi_x - g.x0_m) / g.cell_m)) + 2;
    g.ny = static_cast<std::size_t>(std::floor((hi_y - g.y0_m) / g.cell_m)) + 2;
    g.candidate_m.assign(g.nx * g.ny, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t k = 0; k < points.size(); ++k) {
        if (!candidate(k)) continue;
        const auto i = static_cast<std::size_t>((points[k].x - g.x0_m) / g.cell_m);
        const auto j = static_cast<std::size_t>((points[k].y - g.y0_m) / g.cell_m);
        float& c = g.candidate_m[std::min(j, g.ny - 1) * g.nx + std::min(i, g.nx - 1)];
        if (!(c <= points[k].z)) c = points[k].z;  // NaN compares false: the first fills it
    }
    return g;
}

// Cells whose candidate lies within tol of the reference surface.
std::vector<std::uint8_t> within(std::span<const float> z,
                                 std::span<const float> reference,
                                 double tol_m) {
    std::vector<std::uint8_t> keep(z.size(), 0U);
    for (std::size_t k = 0; k < z.size(); ++k)
        keep[k] = std::isfinite(z[k]) && static_cast<double>(z[k]) - reference[k] <= tol_m ? 1 : 0;
    return keep;
}

}  // namespace

GroundModel build_ground_model(std::span<const core::PointXYZI> points,
                               const GroundConfig& config,
                               std::span<const std::uint8_t> exclude) {
    if (!(config.cell_m > 0.0) || !(config.max_slope >= 0.0) || !(config.inlier_tol_m >= 0.0)) {
        throw std::invalid_argument("ground: cell_m must be positive, max_slope and tol >= 0");
    }
    if (!exclude.empty() && exclude.size() != points.size()) {
        throw std::invalid_argument("ground: exclude must be empty or one per point");
    }
    GroundModel g = candidate_grid(points, config, exclude);
    if (g.candidate_m.empty()) return g;
    std::vector<float> z = g.candidate_m;
    const double rise_per_cell = config.max_slope * config.cell_m;
    drop_ghosts(z, g.nx, g.ny, {g.x0_m, g.y0_m, g.cell_m, config.max_slope, config.inlier_tol_m});
    drop_pits(z, g.nx, g.ny, config.inlier_tol_m + rise_per_cell * std::sqrt(2.0));
    // Step 3: the cone test rejects what stands on the ground; step 4's planes then reject what
    // the cone let through beside the road (a hedge's foot within one cell of it), and fill.
    const std::vector<float> envelope = lower_envelope(z, g.nx, g.ny, rise_per_cell);
    std::vector<std::uint8_t> keep = within(z, envelope, config.inlier_tol_m);
    // The check's planes span a wider window (four times the cells) than the fill's, so that the
    // road around an object outweighs the object's own lowest returns.
    const std::vector<float> planes =
        fill_planes(z, keep, g.nx, g.ny, 4 * config.fit_min_cells, rise_per_cell);
    const std::vector<std::uint8_t> refit = within(z, planes, config.inlier_tol_m);
    for (std::size_t k = 0; k < keep.size(); ++k)
        keep[k] = keep[k] != 0 && refit[k] != 0 ? 1 : 0;
    g.fill_radius_cells.assign(keep.size(), 0U);
    g.fill_sd_cm.assign(keep.size(), 0U);
    g.height_m =
        fill_planes(z, keep, g.nx, g.ny, config.fit_min_cells, rise_per_cell, g.fill_radius_cells,
                    g.fill_sd_cm, {config.cell_m, config.plane_sd_m, config.grade_sd});
    if (std::count(keep.begin(), keep.end(), std::uint8_t{1}) == 0) {
        g.height_m.clear();
        g.fill_radius_cells.clear();
        g.fill_sd_cm.clear();
    }
    g.kept = std::move(keep);
    return g;
}

GroundModel build_ground_model(std::span<const core::PointXYZI> points,
                               std::span<const core::PointLabel> labels,
                               const GroundConfig& config) {
    std::vector<std::uint8_t> exclude;
    if (labels.size() == points.size()) {
        exclude.resize(points.size());
        for (std::size_t k = 0; k < points.size(); ++k) {
            const core::PointLabel& l = labels[k];
            const bool thing = l.class_id < core::kNumClasses &&
                               core::is_thing(static_cast<core::ClassId>(l.class_id));
            exclude[k] = l.instance_id != 0 || thing ? 1 : 0;
        }
    }
    return build_ground_model(points, config, exclude);
}

}  // namespace zopp::ground
