// SPDX-License-Identifier: MIT
#include "zopp/synth/generator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace zopp::synth::detail {

using core::ClassId;

Generator::Generator(const Scenario& scenario, std::uint64_t seed, World& world)
    : s_(scenario), w_(world), rng_(hash_key(seed, 0x5EED)) {
    const auto n = static_cast<std::size_t>(scenario.frames);
    times_.resize(n);
    for (std::size_t f = 0; f < n; ++f)
        times_[f] = static_cast<double>(f) / scenario.frame_rate_hz;
    duration_s_ = times_.back();
    ego_end_x_ = scenario.ego.speed_mps * duration_s_;
    x_lo_ = -scenario.population.view_behind_m;
    x_hi_ = ego_end_x_ + scenario.population.view_ahead_m;
    // Nothing moves faster than the fastest vehicle, a cyclist (7 m/s) or the ego.
    const double fastest = std::max(
        {scenario.population.vehicle_speed_max_mps + 1.0, 7.0, scenario.ego.speed_mps + 1.0});
    max_closing_m_ = 2.0 * fastest / scenario.frame_rate_hz + 1e-6;
}

void Generator::run() {
    make_ego();
    make_buildings();
    make_trees_and_bushes();
    make_poles_and_signs();
    make_traffic_lights();
    make_parked_vehicles();
    make_cones();
    make_parked_bicycles();
    make_pedestrians(/*walking=*/false);
    make_moving_vehicles();
    make_two_wheelers(/*motor=*/true);
    make_two_wheelers(/*motor=*/false);
    make_pedestrians(/*walking=*/true);
}

int Generator::count(double per_100m) {
    const double expected = per_100m * (x_hi_ - x_lo_) / 100.0;
    return static_cast<int>(std::floor(expected + rng_.uniform()));
}

void Generator::make_ego() {
    const double y0 = street().lane_center_y(+1, s_.ego.lane);
    const double omega = 2.0 * kPi / s_.ego.wobble_period_s;
    const double a = s_.ego.lateral_wobble_m;
    const double v = s_.ego.speed_mps;
    for (std::size_t f = 0; f < times_.size(); ++f) {
        const double t = times_[f];
        Pose2 pose{v * t, y0 + a * std::sin(omega * t), 0.0};
        pose.yaw_rad = std::atan2(a * omega * std::cos(omega * t), std::max(v, 1e-3));
        if (v < 1e-6) pose.yaw_rad = 0.0;
        ego_.push_back(pose);
        core::FramePose frame;
        frame.index = f;
        frame.timestamp_s = t;
        frame.T_world_vehicle = core::SE3::from_yaw(pose.yaw_rad, {pose.x, pose.y, 0.0});
        w_.ego_poses.push_back(frame);
    }
    // The ego's body (rear axle origin, 4.8 m long, 2 m wide) plus a margin.
    Footprint ego;
    for (const Pose2& pose : ego_) {
        Rect r = make_rect(pose, 2.4 + 0.8, 1.0 + 0.4);
        r.center += 1.4 * Eigen::Vector2d(r.c, r.s);
        ego.push_back(r);
    }
    taken_.push_back(with_bounds(std::move(ego)));
}

Footprint Generator::footprint(const ObjectModel& model,
                               const std::vector<AgentState>& states,
                               double margin) {
    constexpr double kHeadroomM = 2.0;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300);
    Eigen::Vector2d hi = Eigen::Vector2d::Constant(-1e300);
    for (const Part& part : model.parts) {
        const bool frustum = part.shape == Shape::kFrustum;
        const double bottom = frustum ? part.center.z() : part.center.z() - part.half.z();
        if (bottom >= kHeadroomM) continue;
        const Eigen::Vector2d reach =
            frustum ? Eigen::Vector2d::Constant(std::max(part.half.x(), part.half.y()))
                    : Eigen::Vector2d(part.half.x() + part.swing_m, part.half.y());
        lo = lo.cwiseMin(part.center.head<2>() - reach);
        hi = hi.cwiseMax(part.center.head<2>() + reach);
    }
    Footprint fp;
    if (lo.x() > hi.x()) return fp;
    const Eigen::Vector2d offset = 0.5 * (lo + hi);
    const Eigen::Vector2d half = 0.5 * (hi - lo) + Eigen::Vector2d::Constant(margin);
    for (const AgentState& st : states) {
        const double c = std::cos(st.pose.yaw_rad);
        const double sn = std::sin(st.pose.yaw_rad);
        const Pose2 center{st.pose.x + c * offset.x() - sn * offset.y(),
                           st.pose.y + sn * offset.x() + c * offset.y(), st.pose.yaw_rad};
        fp.push_back(make_rect(center, half.x(), half.y()));
    }
    return fp;
}

bool Generator::is_free(const Footprint& fp) const {
    const Taken candidate = with_bounds(fp);
    return std::none_of(taken_.begin(), taken_.end(), [&](const Taken& other) {
        const bool near = (candidate.lo.array() <= other.hi.array()).all() &&
                          (other.lo.array() <= candidate.hi.array()).all();
        return near && overlap(candidate.rects, other.rects, max_closing_m_);
    });
}

bool Generator::far_enough(const std::vector<AgentState>& states) const {
    const double min_d = (s_.population.distance_scale - 1.0) * 20.0;
    if (min_d <= 0.0) return true;
    for (std::size_t f = 0; f < ego_.size(); ++f) {
        const Pose2& p = states[std::min(f, states.size() - 1)].pose;
        if (std::hypot(p.x - ego_[f].x, p.y - ego_[f].y) < min_d) return false;
    }
    return true;
}

bool Generator::add_agent(ObjectModel model,
                          std::vector<AgentState> states,
                          core::MotionState motion,
                          double margin,
                          bool check) {
    Footprint fp = footprint(model, states, margin);
    if (check && ((!fp.empty() && !is_free(fp)) || !far_enough(states))) return false;
    if (!fp.empty()) taken_.push_back(with_bounds(std::move(fp)));
    Agent agent;
    agent.id = static_cast<std::uint32_t>(w_.agents.size() + 1);
    agent.model = std::move(model);
    agent.motion = motion;
    agent.states = std::move(states);
    w_.agents.push_back(std::move(agent));
    return true;
}

bool Generator::add_static(ObjectModel model, const Pose2& pose, double margin, bool check) {
    return add_agent(std::move(model), {AgentState{pose, 0.0, 0.0}}, core::MotionState::kStatic,
                     margin, check);
}

void Generator::add_stuff(const std::vector<Part>& parts, const Pose2& pose) {
    const double c = std::cos(pose.yaw_rad);
    const double sn = std::sin(pose.yaw_rad);
    const double z0 = street().height_m(pose.x, pose.y);
    for (const Part& part : parts) {
        Primitive p;
        p.shape = part.shape;
        p.center = {pose.x + c * part.center.x() - sn * part.center.y(),
                    pose.y + sn * part.center.x() + c * part.center.y(), z0 + part.center.z()};
        p.half = part.half;
        p.set_yaw(pose.yaw_rad + part.yaw_rad);
        p.class_id = part.class_id;
        p.instance = 0;
        p.material = part.material;
        w_.stuff.push_back(p);
    }
}

std::vector<AgentState> Generator::drive(const Path& path,
                                         const SpeedProfile& profile,
                                         bool walking) {
    const Travel travel = integrate_travel(profile, times_);
    std::vector<AgentState> states(times_.size());
    for (std::size_t f = 0; f < times_.size(); ++f) {
        states[f].pose = path.at(travel.s_m[f]);
        states[f].speed_mps = travel.speed_mps[f];
        states[f].phase_rad = walking ? 2.0 * kPi * travel.s_m[f] / kStrideM : 0.0;
    }
    return states;
}

double Generator::random_x() {
    if (near_ego_) return rng_.uniform(-20.0, ego_end_x_ + 30.0);
    return rng_.uniform(x_lo_, x_hi_);
}

void Generator::stop_or_start(SpeedProfile& profile) {
    if (rng_.chance(0.5)) {
        profile.start_at_s = rng_.uniform(0.1, 0.6) * duration_s_ + 1e-3;
    } else {
        profile.stops = true;
        profile.stop_at_s = rng_.uniform(0.0, 0.35) * duration_s_;
        profile.stop_duration_s = rng_.uniform(0.5, 2.0);
    }
}

bool Generator::near_cross(double x, double margin) const {
    return street().in_cross_band(x, margin + s_.street.sidewalk_width_m);
}

}  // namespace zopp::synth::detail
