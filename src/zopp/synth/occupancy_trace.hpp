// SPDX-License-Identifier: MIT
// The body of trace_segment (a template, so the visitor inlines).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "zopp/core/occupancy_grid.hpp"

namespace zopp::synth {

template <typename Visit>
void trace_segment(const core::GridSpec& spec,
                   const std::array<std::size_t, 3>& dims,
                   const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b,
                   Visit&& visit) {
    const Eigen::Vector3d d = b - a;
    // Clip the segment to the grid box.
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
    const Eigen::Vector3d start = a + t0 * d;
    std::array<std::int64_t, 3> cell{};
    std::array<std::int64_t, 3> end_cell{};
    std::array<std::int64_t, 3> step{};
    std::array<double, 3> t_next{};
    std::array<double, 3> t_delta{};
    const Eigen::Vector3d end = a + t1 * d;
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const auto i = static_cast<int>(axis);
        const auto n = static_cast<std::int64_t>(dims[axis]);
        auto index = [&](double x) {
            const auto c =
                static_cast<std::int64_t>(std::floor((x - spec.min_m[i]) / spec.voxel_m));
            return std::clamp<std::int64_t>(c, 0, n - 1);
        };
        cell[axis] = index(start[i]);
        end_cell[axis] = index(end[i]);
        if (d[i] > 0.0) {
            step[axis] = 1;
            const double boundary =
                spec.min_m[i] + static_cast<double>(cell[axis] + 1) * spec.voxel_m;
            t_next[axis] = t0 + (boundary - start[i]) / d[i];
            t_delta[axis] = spec.voxel_m / d[i];
        } else if (d[i] < 0.0) {
            step[axis] = -1;
            const double boundary = spec.min_m[i] + static_cast<double>(cell[axis]) * spec.voxel_m;
            t_next[axis] = t0 + (boundary - start[i]) / d[i];
            t_delta[axis] = -spec.voxel_m / d[i];
        } else {
            step[axis] = 0;
            t_next[axis] = 1e300;
            t_delta[axis] = 1e300;
        }
    }
    const std::size_t max_steps = dims[0] + dims[1] + dims[2] + 3;
    for (std::size_t k = 0; k < max_steps; ++k) {
        visit((static_cast<std::size_t>(cell[0]) * dims[1] + static_cast<std::size_t>(cell[1])) *
                  dims[2] +
              static_cast<std::size_t>(cell[2]));
        if (cell == end_cell) return;
        std::size_t axis = 0;
        if (t_next[1] < t_next[axis]) axis = 1;
        if (t_next[2] < t_next[axis]) axis = 2;
        if (t_next[axis] > t1) return;
        cell[axis] += step[axis];
        if (cell[axis] < 0 || cell[axis] >= static_cast<std::int64_t>(dims[axis])) return;
        t_next[axis] += t_delta[axis];
    }
}

}  // namespace zopp::synth
