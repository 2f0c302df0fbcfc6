// SPDX-License-Identifier: MIT
// Agent motion: a path made of straight segments and circular arcs (so headings are smooth and
// turns are real turns), travelled with a speed profile that can stop and start again.
#pragma once

#include <vector>

namespace zopp::synth {

/// A planar pose on the ground: position and heading (counter-clockwise from +x).
struct Pose2 {
    double x = 0.0;
    double y = 0.0;
    double yaw_rad = 0.0;
};

/// A path from a start pose: segments of given length and constant curvature (0 = straight,
/// > 0 turns left). Beyond its ends it continues straight along the end headings.
class Path {
  public:
    explicit Path(const Pose2& start) : start_(start) {}
    Path& straight(double length_m) { return arc(length_m, 0.0); }
    Path& arc(double length_m, double curvature_per_m);
    /// Turns by angle_rad (> 0 left) on a circle of radius_m.
    Path& turn(double angle_rad, double radius_m);

    [[nodiscard]] Pose2 at(double s_m) const;
    [[nodiscard]] double length_m() const;

  private:
    struct Segment {
        double length_m;
        double curvature;
    };
    Pose2 start_;
    std::vector<Segment> segments_;
};

/// Cruise at speed_mps; optionally brake at stop_at_s (deceleration brake_mps2) to a standstill,
/// wait stop_duration_s, then accelerate (accel_mps2) back to the cruise speed. Or, with
/// start_at_s > 0, stand still until then and accelerate away (a start from a queue).
struct SpeedProfile {
    double speed_mps = 0.0;
    double start_at_s = 0.0;
    bool stops = false;
    double stop_at_s = 0.0;
    double stop_duration_s = 0.0;
    double brake_mps2 = 3.5;
    double accel_mps2 = 2.0;

    [[nodiscard]] double speed_at(double t_s) const;
};

/// Arc length travelled and speed at each of the given times (increasing, from 0), integrated
/// with a fixed 5 ms step so the result is exactly reproducible.
struct Travel {
    std::vector<double> s_m;
    std::vector<double> speed_mps;
};
[[nodiscard]] Travel integrate_travel(const SpeedProfile& profile,
                                      const std::vector<double>& times_s);

}  // namespace zopp::synth
