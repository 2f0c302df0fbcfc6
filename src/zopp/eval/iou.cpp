// SPDX-License-Identifier: MIT
#include "zopp/eval/iou.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "zopp/core/angle.hpp"

namespace zopp::eval {
namespace {

constexpr double kTinySide_m = 1e-2;
constexpr double kHugeSide_m = 1e6;

bool degenerate(const Eigen::Vector3d& size, int sides) {
    for (int i = 0; i < sides; ++i) {
        if (!(size[i] > kTinySide_m) || !(size[i] < kHugeSide_m)) return true;
    }
    return false;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
}

// Clipping leaves at most 4 + 4 vertices for two quadrilaterals.
struct Polygon {
    std::array<Eigen::Vector2d, 8> v;
    int n = 0;
};

double area(const Polygon& p) {
    double twice = 0.0;
    for (int i = 0; i < p.n; ++i)
        twice +=
            cross(p.v[static_cast<std::size_t>(i)], p.v[static_cast<std::size_t>((i + 1) % p.n)]);
    return 0.5 * twice;
}

}  // namespace

std::array<Eigen::Vector2d, 4> bev_footprint(const core::Box3& box) {
    const double c = std::cos(box.heading_rad);
    const double s = std::sin(box.heading_rad);
    const Eigen::Vector2d along(c * 0.5 * box.size.x(), s * 0.5 * box.size.x());
    const Eigen::Vector2d across(-s * 0.5 * box.size.y(), c * 0.5 * box.size.y());
    const Eigen::Vector2d center = box.center.head<2>();
    return {center + along + across, center - along + across, center - along - across,
            center + along - across};
}

double convex_intersection_area(const std::array<Eigen::Vector2d, 4>& a,
                                const std::array<Eigen::Vector2d, 4>& b) {
    // Clip a by each edge of b (both counter-clockwise): keep the part left of every edge.
    Polygon subject;
    for (std::size_t i = 0; i < 4; ++i)
        subject.v[i] = a[i];
    subject.n = 4;
    for (std::size_t e = 0; e < 4 && subject.n > 0; ++e) {
        const Eigen::Vector2d& p0 = b[e];
        const Eigen::Vector2d edge = b[(e + 1) % 4] - p0;
        Polygon clipped;
        for (int i = 0; i < subject.n; ++i) {
            const Eigen::Vector2d& cur = subject.v[static_cast<std::size_t>(i)];
            const Eigen::Vector2d& nxt = subject.v[static_cast<std::size_t>((i + 1) % subject.n)];
            const double side_cur = cross(edge, cur - p0);
            const double side_nxt = cross(edge, nxt - p0);
            if (side_cur >= 0.0) clipped.v[static_cast<std::size_t>(clipped.n++)] = cur;
            if ((side_cur >= 0.0) != (side_nxt >= 0.0)) {
                const double t = side_cur / (side_cur - side_nxt);
                clipped.v[static_cast<std::size_t>(clipped.n++)] = cur + t * (nxt - cur);
            }
            if (clipped.n >= 8) break;
        }
        subject = clipped;
    }
    return subject.n >= 3 ? std::max(0.0, area(subject)) : 0.0;
}

double iou_bev(const core::Box3& a, const core::Box3& b) {
    if (degenerate(a.size, 2) || degenerate(b.size, 2)) return 0.0;
    const double intersection = convex_intersection_area(bev_footprint(a), bev_footprint(b));
    const double uni = a.size.x() * a.size.y() + b.size.x() * b.size.y() - intersection;
    if (uni <= 1e-6) return 0.0;
    return std::clamp(intersection / uni, 0.0, 1.0);
}

double iou_3d(const core::Box3& a, const core::Box3& b) {
    if (degenerate(a.size, 3) || degenerate(b.size, 3)) return 0.0;
    const double z_overlap =
        std::min(a.center.z() + 0.5 * a.size.z(), b.center.z() + 0.5 * b.size.z()) -
        std::max(a.center.z() - 0.5 * a.size.z(), b.center.z() - 0.5 * b.size.z());
    if (z_overlap <= 0.0) return 0.0;
    // Cheap rejection: footprints whose circumscribed circles do not touch cannot overlap.
    const double reach = 0.5 * (a.size.head<2>().norm() + b.size.head<2>().norm());
    if ((a.center.head<2>() - b.center.head<2>()).squaredNorm() > reach * reach) return 0.0;
    const double intersection =
        convex_intersection_area(bev_footprint(a), bev_footprint(b)) * z_overlap;
    const double uni = core::box_volume_m3(a) + core::box_volume_m3(b) - intersection;
    if (uni <= 1e-6) return 0.0;
    return std::clamp(intersection / uni, 0.0, 1.0);
}

double heading_accuracy(double heading_a_rad, double heading_b_rad) {
    const double d = std::abs(core::wrap_angle_rad(heading_a_rad - heading_b_rad));  // [0, pi]
    return 1.0 - d / std::numbers::pi;
}

}  // namespace zopp::eval
