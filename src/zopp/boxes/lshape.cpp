// SPDX-License-Identifier: MIT
#include "zopp/boxes/lshape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace zopp::boxes {

std::string_view criterion_name(LShapeCriterion criterion) {
    switch (criterion) {
        case LShapeCriterion::kArea:
            return "area";
        case LShapeCriterion::kCloseness:
            return "closeness";
        case LShapeCriterion::kVariance:
            return "variance";
    }
    return "variance";
}

std::optional<LShapeCriterion> criterion_from_name(std::string_view name) {
    if (name == "area") return LShapeCriterion::kArea;
    if (name == "closeness") return LShapeCriterion::kCloseness;
    if (name == "variance") return LShapeCriterion::kVariance;
    return std::nullopt;
}

namespace {

struct Extremes {
    double min1 = std::numeric_limits<double>::infinity();
    double max1 = -std::numeric_limits<double>::infinity();
    double min2 = std::numeric_limits<double>::infinity();
    double max2 = -std::numeric_limits<double>::infinity();
};

Extremes extremes(std::span<const Eigen::Vector2d> points, double c, double s) {
    Extremes e;
    for (const Eigen::Vector2d& p : points) {
        const double a = c * p.x() + s * p.y();
        const double b = -s * p.x() + c * p.y();
        e.min1 = std::min(e.min1, a);
        e.max1 = std::max(e.max1, a);
        e.min2 = std::min(e.min2, b);
        e.max2 = std::max(e.max2, b);
    }
    return e;
}

// Higher is better for every criterion.
double score(std::span<const Eigen::Vector2d> points,
             double c,
             double s,
             const LShapeConfig& config) {
    const Extremes e = extremes(points, c, s);
    if (config.criterion == LShapeCriterion::kArea) return -(e.max1 - e.min1) * (e.max2 - e.min2);
    if (config.criterion == LShapeCriterion::kCloseness) {
        // Zhang et al. eq. (closeness): each point scores 1 / max(distance to its nearer edge, d0).
        double sum = 0.0;
        for (const Eigen::Vector2d& p : points) {
            const double a = c * p.x() + s * p.y();
            const double b = -s * p.x() + c * p.y();
            const double d1 = std::min(e.max1 - a, a - e.min1);
            const double d2 = std::min(e.max2 - b, b - e.min2);
            sum += 1.0 / std::max(std::min(d1, d2), config.closeness_d0_m);
        }
        return sum;
    }
    // Variance: the points are split by their nearer edge; the criterion is minus the sum of the
    // variances of the edge distances within each set (one pass, Welford-free sums suffice at
    // these magnitudes: distances are below a few tens of metres).
    double n1 = 0.0, s1 = 0.0, q1 = 0.0, n2 = 0.0, s2 = 0.0, q2 = 0.0;
    for (const Eigen::Vector2d& p : points) {
        const double a = c * p.x() + s * p.y();
        const double b = -s * p.x() + c * p.y();
        const double d1 = std::min(e.max1 - a, a - e.min1);
        const double d2 = std::min(e.max2 - b, b - e.min2);
        if (d1 < d2) {
            n1 += 1.0;
            s1 += d1;
            q1 += d1 * d1;
        } else {
            n2 += 1.0;
            s2 += d2;
            q2 += d2 * d2;
        }
    }
    const double v1 = n1 > 0.0 ? q1 / n1 - (s1 / n1) * (s1 / n1) : 0.0;
    const double v2 = n2 > 0.0 ? q2 / n2 - (s2 / n2) * (s2 / n2) : 0.0;
    return -(v1 + v2);
}

}  // namespace

Rect2 rect_at_yaw(std::span<const Eigen::Vector2d> points, double yaw_rad) {
    const double c = std::cos(yaw_rad);
    const double s = std::sin(yaw_rad);
    const Extremes e = extremes(points, c, s);
    const double a = 0.5 * (e.min1 + e.max1);
    const double b = 0.5 * (e.min2 + e.max2);
    Rect2 r;
    r.center = {c * a - s * b, s * a + c * b};
    r.extent1_m = e.max1 - e.min1;
    r.extent2_m = e.max2 - e.min2;
    r.yaw_rad = yaw_rad;
    return r;
}

std::optional<Rect2> fit_lshape(std::span<const Eigen::Vector2d> points,
                                const LShapeConfig& config) {
    if (points.empty()) return std::nullopt;
    const double step = std::clamp(config.angle_step_rad, 1e-4, std::numbers::pi / 4.0);
    const int steps = std::max(1, static_cast<int>(std::ceil(std::numbers::pi / 2.0 / step)));
    double best_yaw = 0.0;
    double best = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < steps; ++k) {
        const double yaw = k * step;
        if (yaw >= std::numbers::pi / 2.0) break;
        const double value = score(points, std::cos(yaw), std::sin(yaw), config);
        // Strictly better only: ties keep the smallest yaw, so the result is deterministic.
        if (value > best + 1e-12 * std::max(1.0, std::abs(best))) {
            best = value;
            best_yaw = yaw;
        }
    }
    return rect_at_yaw(points, best_yaw);
}

}  // namespace zopp::boxes
