// SPDX-License-Identifier: MIT
#include "zopp/synth/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::synth::detail {

Rect make_rect(const Pose2& pose, double half_length, double half_width) {
    return {{pose.x, pose.y},
            half_length,
            half_width,
            std::cos(pose.yaw_rad),
            std::sin(pose.yaw_rad),
            std::hypot(half_length, half_width)};
}

bool overlap(const Rect& a, const Rect& b) {
    const Eigen::Vector2d d = b.center - a.center;
    const double reach = a.radius + b.radius;
    if (d.squaredNorm() > reach * reach) return false;
    const Eigen::Vector2d axes[4] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
    for (const Eigen::Vector2d& axis : axes) {
        const double ra = a.half_length * std::abs(axis.dot(Eigen::Vector2d(a.c, a.s))) +
                          a.half_width * std::abs(axis.dot(Eigen::Vector2d(-a.s, a.c)));
        const double rb = b.half_length * std::abs(axis.dot(Eigen::Vector2d(b.c, b.s))) +
                          b.half_width * std::abs(axis.dot(Eigen::Vector2d(-b.s, b.c)));
        if (std::abs(d.dot(axis)) > ra + rb) return false;
    }
    return true;
}

Taken with_bounds(Footprint rects) {
    Taken t{std::move(rects), Eigen::Vector2d::Constant(1e300), Eigen::Vector2d::Constant(-1e300)};
    for (const Rect& r : t.rects) {
        const double reach = r.half_length + r.half_width;
        t.lo = t.lo.cwiseMin(r.center - Eigen::Vector2d::Constant(reach));
        t.hi = t.hi.cwiseMax(r.center + Eigen::Vector2d::Constant(reach));
    }
    return t;
}

bool overlap(const Footprint& a, const Footprint& b, double max_closing_m) {
    const std::size_t n = std::max(a.size(), b.size());
    std::size_t i = 0;
    while (i < n) {
        const Rect& ra = a[std::min(i, a.size() - 1)];
        const Rect& rb = b[std::min(i, b.size() - 1)];
        const double gap = (rb.center - ra.center).norm() - ra.radius - rb.radius;
        if (gap <= 0.0) {
            if (overlap(ra, rb)) return true;
            ++i;
        } else {
            i += 1 + static_cast<std::size_t>(gap / max_closing_m);
        }
    }
    return false;
}

}  // namespace zopp::synth::detail
