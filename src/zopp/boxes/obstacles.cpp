// SPDX-License-Identifier: MIT
#include "zopp/boxes/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace zopp::boxes {

ObstacleIndex::ObstacleIndex(std::span<const core::PointXYZI> points, const ObstacleConfig& config)
    : voxel_m_(config.voxel_m), cell_m_(config.cell_m), half_extent_m_(config.half_extent_m) {
    if (!(config.voxel_m > 0.0 && config.cell_m >= config.voxel_m && config.half_extent_m > 0.0))
        throw std::invalid_argument("obstacle index: voxel, cell and extent must be positive");
    // Voxel indices are int16: the extent must fit.
    const double limit = 32000.0 * config.voxel_m;
    if (config.half_extent_m > limit || std::abs(config.min_z_m) > limit ||
        std::abs(config.max_z_m) > limit)
        throw std::invalid_argument("obstacle index: extent too large for the voxel size");
    cells_ = static_cast<std::size_t>(std::ceil(2.0 * half_extent_m_ / cell_m_));
    if (cells_ > 65535) throw std::invalid_argument("obstacle index: more than 65535 cells a side");
    // (cell, voxel) of every kept return; sorted and deduplicated, one return per voxel.
    std::vector<std::pair<std::uint32_t, std::array<std::int16_t, 3>>> keyed;
    keyed.reserve(points.size());
    const double inv_voxel = 1.0 / voxel_m_;
    for (const core::PointXYZI& p : points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        if (std::abs(p.x) >= half_extent_m_ || std::abs(p.y) >= half_extent_m_ ||
            p.z < config.min_z_m || p.z > config.max_z_m)
            continue;
        const auto cx = static_cast<std::size_t>((p.x + half_extent_m_) / cell_m_);
        const auto cy = static_cast<std::size_t>((p.y + half_extent_m_) / cell_m_);
        if (cx >= cells_ || cy >= cells_) continue;
        const std::array<std::int16_t, 3> v = {
            static_cast<std::int16_t>(std::floor(p.x * inv_voxel)),
            static_cast<std::int16_t>(std::floor(p.y * inv_voxel)),
            static_cast<std::int16_t>(std::floor(p.z * inv_voxel))};
        keyed.emplace_back(static_cast<std::uint32_t>(cy * cells_ + cx), v);
    }
    std::sort(keyed.begin(), keyed.end());
    keyed.erase(std::unique(keyed.begin(), keyed.end()), keyed.end());
    // Only the cells that hold returns are listed (most of the square is empty where the
    // returns are sparse; the boxes stage holds a window of frames' indexes: docs/batch.md).
    row_first_.assign(cells_ + 1, 0U);
    voxels_.reserve(keyed.size());
    for (std::size_t k = 0; k < keyed.size(); ++k) {
        const std::uint32_t cell = keyed[k].first;
        if (k == 0 || cell != keyed[k - 1].first) {
            cell_x_.push_back(static_cast<std::uint16_t>(cell % cells_));
            cell_start_.push_back(static_cast<std::uint32_t>(k));
            ++row_first_[cell / cells_ + 1];
        }
        voxels_.push_back(keyed[k].second);
    }
    cell_start_.push_back(static_cast<std::uint32_t>(keyed.size()));
    for (std::size_t row = 0; row < cells_; ++row)
        row_first_[row + 1] += row_first_[row];
}

template <typename Visit>
void ObstacleIndex::for_each_in_box(const core::Box3& box,
                                    double z_floor_m,
                                    double margin_m,
                                    Visit&& visit) const {
    if (voxels_.empty()) return;
    const double c = std::cos(box.heading_rad);
    const double s = std::sin(box.heading_rad);
    const double hl = 0.5 * box.size.x() + std::max(0.0, margin_m);
    const double hw = 0.5 * box.size.y() + std::max(0.0, margin_m);
    const double z_lo = std::max(box.center.z() - 0.5 * box.size.z(), z_floor_m);
    const double z_hi = box.center.z() + 0.5 * box.size.z();
    if (!(z_lo < z_hi)) return;
    // The footprint's bounding square in cells.
    const double rx = std::abs(c) * hl + std::abs(s) * hw;
    const double ry = std::abs(s) * hl + std::abs(c) * hw;
    const auto cell_of = [&](double v) {
        return static_cast<long>(std::floor((v + half_extent_m_) / cell_m_));
    };
    const long last = static_cast<long>(cells_) - 1;
    const long x0 = std::max(0L, cell_of(box.center.x() - rx));
    const long x1 = std::min(last, cell_of(box.center.x() + rx));
    const long y0 = std::max(0L, cell_of(box.center.y() - ry));
    const long y1 = std::min(last, cell_of(box.center.y() + ry));
    for (long cy = y0; cy <= y1; ++cy) {
        // The row's listed cells, from x0 on (in x order, as the voxels are).
        const auto row = static_cast<std::size_t>(cy);
        const auto row_end = cell_x_.begin() + row_first_[row + 1];
        for (auto it = std::lower_bound(cell_x_.begin() + row_first_[row], row_end, x0);
             it != row_end && *it <= x1; ++it) {
            const auto cell = static_cast<std::size_t>(it - cell_x_.begin());
            for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
                const std::array<std::int16_t, 3>& v = voxels_[k];
                // The voxel's centre stands for its return.
                const double px = (v[0] + 0.5) * voxel_m_;
                const double py = (v[1] + 0.5) * voxel_m_;
                const double pz = (v[2] + 0.5) * voxel_m_;
                if (pz < z_lo || pz > z_hi) continue;
                const double dx = px - box.center.x();
                const double dy = py - box.center.y();
                if (std::abs(c * dx + s * dy) <= hl && std::abs(-s * dx + c * dy) <= hw)
                    visit(px, py, pz);
            }
        }
    }
}

std::size_t ObstacleIndex::count_in_box(const core::Box3& box,
                                        double z_floor_m,
                                        double margin_m) const {
    std::size_t count = 0;
    for_each_in_box(box, z_floor_m, margin_m, [&](double, double, double) { ++count; });
    return count;
}

void ObstacleIndex::collect_in_box(const core::Box3& box,
                                   double z_floor_m,
                                   double margin_m,
                                   std::vector<Eigen::Vector3d>& out) const {
    for_each_in_box(box, z_floor_m, margin_m,
                    [&](double x, double y, double z) { out.emplace_back(x, y, z); });
}

double top_beam_elevation(std::span<const core::PointXYZI> points, const Eigen::Vector3d& sensor) {
    constexpr double kMinRange_m = 5.0;  // near returns (the ego's own body, a wall) say little
    double top = -std::numeric_limits<double>::infinity();
    for (const core::PointXYZI& p : points) {
        const double dx = p.x - sensor.x();
        const double dy = p.y - sensor.y();
        const double r = std::sqrt(dx * dx + dy * dy);
        if (!(r > kMinRange_m) || !std::isfinite(p.z)) continue;
        top = std::max(top, std::atan2(p.z - sensor.z(), r));
    }
    return std::isfinite(top) ? top : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace zopp::boxes
