// SPDX-License-Identifier: MIT
// Voxel traversal of a segment through a dense grid (3D DDA, Amanatides and Woo). One walk for
// the synthetic truth's visibility masks and the occupancy stage's, so that they agree voxel for
// voxel on the same rays. It can stop early (camera rays stop at the first occupied voxel) and
// tells the visitor which voxel is the segment's last.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "zopp/core/occupancy_grid.hpp"

namespace zopp::core {

/// Calls visit(linear index, is_last) for the voxels the segment a -> b crosses, in order, the
/// part outside the grid skipped; visit returns false to stop. is_last marks the voxel holding
/// b (only when b lies inside the grid).
template <typename Visit>
void trace_segment(const core::GridSpec& spec,
                   const std::array<std::size_t, 3>& dims,
                   const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b,
                   Visit&& visit) {
    const Eigen::Vector3d d = b - a;
    double t0 = 0.0;
    double t1 = 1.0;
    for (int axis = 0; axis < 3; ++axis) {
        if (std::abs(d[axis]) < 1e-12) {
            if (a[axis] < spec.min_m[axis] || a[axis] >= spec.max_m[axis]) return;
            continue;
        }
        double lo = (spec.min_m[axis] - a[axis]) / d[axis];
        double hi = (spec.max_m[axis] - a[axis]) / d[axis];
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(t0, lo);
        t1 = std::min(t1, hi);
        if (t0 > t1) return;
    }
    const bool ends_inside = t1 >= 1.0;
    const Eigen::Vector3d start = a + t0 * d;
    const Eigen::Vector3d end = a + t1 * d;
    // A step budget: the walk takes exactly the Manhattan distance between the start and end
    // cells, so round-off can neither overrun the grid nor stop short.
    const std::array<std::int64_t, 3> stride{static_cast<std::int64_t>(dims[1] * dims[2]),
                                             static_cast<std::int64_t>(dims[2]), 1};
    std::array<std::int64_t, 3> remaining{};
    std::array<std::int64_t, 3> step{};
    std::array<double, 3> t_next{};
    std::array<double, 3> t_delta{};
    std::int64_t linear = 0;
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const auto i = static_cast<int>(axis);
        const auto n = static_cast<std::int64_t>(dims[axis]);
        auto index = [&](double x) {
            const auto c =
                static_cast<std::int64_t>(std::floor((x - spec.min_m[i]) / spec.voxel_m));
            return std::clamp<std::int64_t>(c, 0, n - 1);
        };
        const std::int64_t cell = index(start[i]);
        const std::int64_t last = index(end[i]);
        linear += cell * stride[axis];
        remaining[axis] = last > cell ? last - cell : cell - last;
        step[axis] = last >= cell ? stride[axis] : -stride[axis];
        if (d[i] != 0.0) {
            const double boundary =
                spec.min_m[i] + static_cast<double>(cell + (d[i] > 0.0 ? 1 : 0)) * spec.voxel_m;
            t_next[axis] = t0 + (boundary - start[i]) / d[i];
            t_delta[axis] = spec.voxel_m / std::abs(d[i]);
        } else {
            t_next[axis] = 1e300;
            t_delta[axis] = 0.0;
        }
    }
    // Axes with no steps left never win the comparison; ties go to the lower axis, as in the
    // truth's walk. The loop keeps each axis's state in its own variables (registers, not an
    // array indexed by the axis), with the same arithmetic: the same voxels in the same order.
    constexpr double kNever = std::numeric_limits<double>::infinity();
    double tx = remaining[0] == 0 ? kNever : t_next[0];
    double ty = remaining[1] == 0 ? kNever : t_next[1];
    double tz = remaining[2] == 0 ? kNever : t_next[2];
    std::int64_t rx = remaining[0];
    std::int64_t ry = remaining[1];
    std::int64_t rz = remaining[2];
    std::int64_t left = rx + ry + rz;
    if (!visit(static_cast<std::size_t>(linear), ends_inside && left == 0)) return;
    for (; left > 0; --left) {
        if (tx <= ty && tx <= tz) {
            linear += step[0];
            tx = --rx == 0 ? kNever : tx + t_delta[0];
        } else if (ty <= tz) {
            linear += step[1];
            ty = --ry == 0 ? kNever : ty + t_delta[1];
        } else {
            linear += step[2];
            tz = --rz == 0 ? kNever : tz + t_delta[2];
        }
        if (!visit(static_cast<std::size_t>(linear), ends_inside && left == 1)) return;
    }
}

}  // namespace zopp::core
