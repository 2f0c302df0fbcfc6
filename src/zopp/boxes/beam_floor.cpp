// SPDX-License-Identifier: MIT
#include "zopp/boxes/beam_floor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace zopp::boxes {

double beam_floor_z(const Eigen::Vector3d& p_vehicle,
                    std::span<const LidarBeams> lidars,
                    double gap_rad) {
    double floor = -std::numeric_limits<double>::infinity();
    for (const LidarBeams& l : lidars) {
        const Eigen::Vector3d q = l.T_vehicle_lidar.inverse() * p_vehicle;
        const double r = q.head<2>().norm();
        const double e = std::atan2(q.z(), r);
        for (const double b : l.elevations_rad) {
            if (std::abs(b - e) <= gap_rad) continue;  // p's own beam
            const double z =
                (l.T_vehicle_lidar * Eigen::Vector3d(q.x(), q.y(), r * std::tan(b))).z();
            if (z < p_vehicle.z() && z > floor) floor = z;
        }
    }
    return floor;
}

namespace {

// The mean of N(0, 1) truncated to [a, b], a < b, with a >= -b (the interval's nearer end on the
// positive side or straddling 0): Phi's differences from the upper tail, where erfc keeps its
// precision out to 26 sd.
double standard_truncated_mean(double a, double b) {
    const double phi_a = std::exp(-0.5 * a * a), phi_b = std::exp(-0.5 * b * b);
    const double mass = std::erfc(a / std::numbers::sqrt2) - std::erfc(b / std::numbers::sqrt2);
    if (!(mass > 0.0)) return a;  // beyond erfc's range: the mass sits at the nearer end
    // phi = e^(-x^2/2) / sqrt(2 pi), tail mass = erfc(x / sqrt 2) / 2.
    return (phi_a - phi_b) / mass * 2.0 / std::sqrt(2.0 * std::numbers::pi);
}

}  // namespace

double truncated_normal_mean(double prior_m, double sd_m, double lo_m, double hi_m) {
    if (!(hi_m > lo_m)) return lo_m;
    if (!std::isfinite(sd_m)) return 0.5 * (lo_m + hi_m);
    if (!(sd_m > 0.0)) return std::clamp(prior_m, lo_m, hi_m);
    const double a = (lo_m - prior_m) / sd_m, b = (hi_m - prior_m) / sd_m;
    // Mirror so that the interval's nearer end lies on the positive side (or it straddles 0).
    const double t = a >= -b ? standard_truncated_mean(a, b) : -standard_truncated_mean(-b, -a);
    return std::clamp(prior_m + sd_m * t, lo_m, hi_m);
}

}  // namespace zopp::boxes
