// SPDX-License-Identifier: MIT
#include "zopp/synth/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::synth {
namespace {

Pose2 advance(const Pose2& p, double length, double curvature) {
    if (std::abs(curvature) < 1e-12) {
        return {p.x + length * std::cos(p.yaw_rad), p.y + length * std::sin(p.yaw_rad), p.yaw_rad};
    }
    const double yaw = p.yaw_rad + curvature * length;
    return {p.x + (std::sin(yaw) - std::sin(p.yaw_rad)) / curvature,
            p.y - (std::cos(yaw) - std::cos(p.yaw_rad)) / curvature, yaw};
}

}  // namespace

Path& Path::arc(double length_m, double curvature_per_m) {
    if (length_m > 0.0) segments_.push_back({length_m, curvature_per_m});
    return *this;
}

Path& Path::turn(double angle_rad, double radius_m) {
    const double curvature = (angle_rad >= 0.0 ? 1.0 : -1.0) / radius_m;
    return arc(std::abs(angle_rad) * radius_m, curvature);
}

double Path::length_m() const {
    double total = 0.0;
    for (const Segment& segment : segments_)
        total += segment.length_m;
    return total;
}

Pose2 Path::at(double s_m) const {
    if (s_m <= 0.0) return advance(start_, s_m, 0.0);  // straight back from the start
    Pose2 pose = start_;
    double remaining = s_m;
    for (const Segment& segment : segments_) {
        if (remaining <= segment.length_m) return advance(pose, remaining, segment.curvature);
        pose = advance(pose, segment.length_m, segment.curvature);
        remaining -= segment.length_m;
    }
    return advance(pose, remaining, 0.0);
}

double SpeedProfile::speed_at(double t_s) const {
    if (start_at_s > 0.0)
        return t_s <= start_at_s ? 0.0 : std::min(speed_mps, accel_mps2 * (t_s - start_at_s));
    if (!stops || t_s <= stop_at_s) return speed_mps;
    const double brake_s = speed_mps / brake_mps2;
    double t = t_s - stop_at_s;
    if (t < brake_s) return speed_mps - brake_mps2 * t;
    t -= brake_s;
    if (t < stop_duration_s) return 0.0;
    t -= stop_duration_s;
    return std::min(speed_mps, accel_mps2 * t);
}

Travel integrate_travel(const SpeedProfile& profile, const std::vector<double>& times_s) {
    constexpr double kStep = 0.005;
    Travel travel;
    travel.s_m.reserve(times_s.size());
    travel.speed_mps.reserve(times_s.size());
    double s = 0.0;
    double t = 0.0;
    for (const double target : times_s) {
        // Midpoint rule on a fixed grid, then a partial step to land exactly on the target.
        while (t + kStep <= target) {
            s += kStep * profile.speed_at(t + 0.5 * kStep);
            t += kStep;
        }
        const double rest = target - t;
        travel.s_m.push_back(s + rest * profile.speed_at(t + 0.5 * rest));
        travel.speed_mps.push_back(profile.speed_at(target));
    }
    return travel;
}

}  // namespace zopp::synth
