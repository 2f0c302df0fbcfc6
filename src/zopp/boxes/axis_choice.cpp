// SPDX-License-Identifier: MIT
#include "zopp/boxes/axis_choice.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace zopp::boxes {

namespace {

// Cost of an observed extent against the size a hypothesis expects along it. squareness: how
// squarely the face that spans this extent was seen (cos^2 of the angle between its normal and
// the line of sight, averaged over the views). A shortfall counts at most kMaxShortfallCost
// (axis_choice.hpp): past it, part of the face was hidden or returned nothing.
struct ExtentCost {
    double cost = 0.0;
    bool capped = false;  ///< a shortfall past the cap
};

ExtentCost extent_cost(double extent_m, double size_m, double sd_m, double squareness) {
    const double over = std::max(0.0, extent_m - size_m) / sd_m;
    const double under = std::max(0.0, size_m - extent_m) / sd_m;
    ExtentCost c;
    c.capped = under * under > kMaxShortfallCost;
    c.cost = over * over + squareness * std::min(under * under, kMaxShortfallCost);
    return c;
}

}  // namespace

AxisChoice choose_length_axis(const Rect2& rect,
                              std::span<const Eigen::Vector2d> viewpoints,
                              const FootprintPrior& prior,
                              std::optional<double> road_axis_rad) {
    const Eigen::Vector2d u(std::cos(rect.yaw_rad), std::sin(rect.yaw_rad));
    const Eigen::Vector2d v(-u.y(), u.x());
    // The face spanning axis 1 has its normal along axis 2, and the other way round.
    double square1 = 0.0, square2 = 0.0;
    std::size_t n = 0;
    for (const Eigen::Vector2d& p : viewpoints) {
        const Eigen::Vector2d d = p - rect.center;
        const double norm = d.norm();
        if (!(norm > 1e-6)) continue;
        const double cu = d.dot(u) / norm, cv = d.dot(v) / norm;
        square1 += cv * cv;
        square2 += cu * cu;
        ++n;
    }
    if (n > 0) {
        square1 /= static_cast<double>(n);
        square2 /= static_cast<double>(n);
    }
    const double sl = std::max(0.05, prior.length_sd_m), sw = std::max(0.05, prior.width_sd_m);
    const ExtentCost l1 = extent_cost(rect.extent1_m, prior.length_m, sl, square1);
    const ExtentCost w2 = extent_cost(rect.extent2_m, prior.width_m, sw, square2);
    const ExtentCost l2 = extent_cost(rect.extent2_m, prior.length_m, sl, square2);
    const ExtentCost w1 = extent_cost(rect.extent1_m, prior.width_m, sw, square1);
    AxisChoice c;
    c.cost_axis1 = l1.cost + w2.cost;
    c.cost_axis2 = l2.cost + w1.cost;
    // Every face short past the cap under both hypotheses (a corner patch, a short stretch of
    // one face): the extents alone cannot tell them apart, so the squarer face is taken for the
    // shorter side (axis_choice.hpp, "partial-view tie-break"), ahead of the road's term.
    c.hidden_tie_break = l1.capped && w2.capped && l2.capped && w1.capped;
    if (c.hidden_tie_break && prior.length_m > prior.width_m && prior.width_m > 0.0) {
        const double log_ratio = 2.0 * std::log(prior.length_m / prior.width_m);
        c.cost_axis1 += square1 * log_ratio;
        c.cost_axis2 += square2 * log_ratio;
    }
    if (road_axis_rad) {
        const double s = std::sin(rect.yaw_rad - *road_axis_rad);
        c.cost_axis1 += kRoadAxisCost * s * s;
        c.cost_axis2 += kRoadAxisCost * (1.0 - s * s);
    }
    const bool axis2 = c.cost_axis2 < c.cost_axis1;
    c.yaw_rad = axis2 ? rect.yaw_rad + 0.5 * std::numbers::pi : rect.yaw_rad;
    c.longer_is_length =
        axis2 == (rect.extent2_m > rect.extent1_m) || rect.extent1_m == rect.extent2_m;
    return c;
}

}  // namespace zopp::boxes
