// SPDX-License-Identifier: MIT
// A ray against an upright (axis-aligned) box, for tests that simulate a LiDAR's returns
// (tests/boxes/sparse_beam_test.cpp, far_ground_test.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Core>

namespace zopp::test {

/// The entry distance along d (from o) into the box [lo, hi], if the ray hits it ahead of o.
inline std::optional<double> hit_box(const Eigen::Vector3d& o,
                                     const Eigen::Vector3d& d,
                                     const Eigen::Vector3d& lo,
                                     const Eigen::Vector3d& hi) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-12) {
            if (o[a] < lo[a] || o[a] > hi[a]) return std::nullopt;
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (t0 > t1 || t0 <= 0.0) return std::nullopt;
    return t0;
}

}  // namespace zopp::test
