// SPDX-License-Identifier: MIT
#include "zopp/boxes/ground.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zopp/core/taxonomy.hpp"

namespace zopp::boxes {

GroundGrid build_ground_grid(std::span<const core::PointXYZI> points,
                             std::span<const core::PointLabel> labels,
                             const GroundConfig& config) {
    GroundGrid g;
    g.cell_m = std::max(0.05, config.cell_m);
    g.half_extent_m = std::max(g.cell_m, config.half_extent_m);
    g.cells = static_cast<std::size_t>(std::ceil(2.0 * g.half_extent_m / g.cell_m));
    g.min_z.assign(g.cells * g.cells, std::numeric_limits<float>::quiet_NaN());
    const bool with_labels = labels.size() == points.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (with_labels) {
            const core::PointLabel& l = labels[i];
            if (l.instance_id != 0) continue;
            if (l.class_id < core::kNumClasses &&
                core::is_thing(static_cast<core::ClassId>(l.class_id)))
                continue;
        }
        const core::PointXYZI& p = points[i];
        if (p.z > config.max_height_m) continue;
        const double cx = (p.x + g.half_extent_m) / g.cell_m;
        const double cy = (p.y + g.half_extent_m) / g.cell_m;
        if (cx < 0.0 || cy < 0.0) continue;
        const auto ix = static_cast<std::size_t>(cx);
        const auto iy = static_cast<std::size_t>(cy);
        if (ix >= g.cells || iy >= g.cells) continue;
        float& cell = g.min_z[iy * g.cells + ix];
        if (!(cell <= p.z)) cell = p.z;  // NaN compares false: the first point fills the cell
    }
    return g;
}

std::optional<double> GroundGrid::median_height(
    double x0, double y0, double x1, double y1, std::vector<float>& scratch) const {
    scratch.clear();
    if (empty()) return std::nullopt;
    const auto index = [&](double v) {
        return static_cast<long>(std::floor((v + half_extent_m) / cell_m));
    };
    const long n = static_cast<long>(cells);
    const long ix0 = std::max(0L, index(x0)), ix1 = std::min(n - 1, index(x1));
    const long iy0 = std::max(0L, index(y0)), iy1 = std::min(n - 1, index(y1));
    for (long iy = iy0; iy <= iy1; ++iy) {
        for (long ix = ix0; ix <= ix1; ++ix) {
            const float z = min_z[static_cast<std::size_t>(iy * n + ix)];
            if (!std::isnan(z)) scratch.push_back(z);
        }
    }
    if (scratch.empty()) return std::nullopt;
    const auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
    std::nth_element(scratch.begin(), mid, scratch.end());
    return static_cast<double>(*mid);
}

}  // namespace zopp::boxes
