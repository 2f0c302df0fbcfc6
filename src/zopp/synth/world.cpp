// SPDX-License-Identifier: MIT
#include "zopp/synth/world.hpp"

#include <cmath>
#include <numbers>

#include "zopp/synth/generator.hpp"
#include "zopp/synth/lidar.hpp"

namespace zopp::synth {
namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

core::SequenceInfo make_sensors(const Scenario& scenario) {
    core::SequenceInfo info;
    info.name = "synth-" + scenario.name;
    info.frame_count = static_cast<std::size_t>(scenario.frames);
    info.frame_rate_hz = scenario.frame_rate_hz;
    const LidarConfig& l = scenario.lidar;
    // The generator knows its beams exactly (synth/lidar.hpp): the sensor's beam table.
    info.lidars.push_back({l.name, core::SE3(Eigen::Matrix3d::Identity(), {l.x_m, 0.0, l.height_m}),
                           beam_elevations_deg(l)});

    const CameraConfig& c = scenario.cameras;
    core::Distortion distortion;
    if (c.k1 != 0.0 || c.k2 != 0.0 || c.p1 != 0.0 || c.p2 != 0.0 || c.k3 != 0.0) {
        distortion = {core::DistortionModel::kRadialTangential, c.k1, c.k2, c.p1, c.p2, c.k3};
    }
    struct Mount {
        double yaw_deg;
        double dx_m;
        double y_m;
        double hfov_deg;
    };
    const Mount mounts[5] = {{0.0, 0.0, 0.0, c.front_hfov_deg},
                             {c.front_side_yaw_deg, -0.1, 0.25, c.front_hfov_deg},
                             {-c.front_side_yaw_deg, -0.1, -0.25, c.front_hfov_deg},
                             {c.side_yaw_deg, -0.3, 0.45, c.side_hfov_deg},
                             {-c.side_yaw_deg, -0.3, -0.45, c.side_hfov_deg}};
    for (std::size_t i = 0; i < 5; ++i) {
        const Mount& m = mounts[i];
        const double yaw = m.yaw_deg * kPi / 180.0;
        const double fx = 0.5 * c.width_px / std::tan(0.5 * m.hfov_deg * kPi / 180.0);
        const core::Intrinsics k{fx, fx, 0.5 * (c.width_px - 1), 0.5 * (c.height_px - 1)};
        // Camera axes in the vehicle frame: x right, y down, z forward (OpenCV).
        Eigen::Matrix3d R;
        R.col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0.0);
        R.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
        R.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
        info.cameras.push_back({kCameraNames[i],
                                core::PinholeCamera(c.width_px, c.height_px, k, distortion),
                                core::SE3(R, {c.x_m + m.dx_m, m.y_m, c.height_m})});
    }
    return info;
}

World generate_world(const Scenario& scenario, std::uint64_t seed) {
    World world;
    world.scenario = scenario;
    world.seed = seed;
    world.frame_count = static_cast<std::size_t>(scenario.frames);
    world.street = StreetLayout(scenario.street);
    world.sensors = make_sensors(scenario);
    detail::Generator(scenario, seed, world).run();
    return world;
}

core::Box3 World::box_world(const Agent& agent, std::size_t frame) const {
    const AgentState& st = agent.state(frame);
    const double z0 = street.height_m(st.pose.x, st.pose.y);
    core::Box3 box;
    box.center = {st.pose.x, st.pose.y, z0 + agent.model.box_bottom_m + 0.5 * agent.model.size.z()};
    box.size = agent.model.size;
    box.heading_rad = std::remainder(st.pose.yaw_rad, 2.0 * kPi);
    if (box.heading_rad <= -kPi) box.heading_rad += 2.0 * kPi;
    return box;
}

void World::agent_primitives(const Agent& agent,
                             std::size_t frame,
                             std::vector<Primitive>& out) const {
    const AgentState& st = agent.state(frame);
    const double c = std::cos(st.pose.yaw_rad);
    const double sn = std::sin(st.pose.yaw_rad);
    const double z0 = street.height_m(st.pose.x, st.pose.y);
    for (const Part& part : agent.model.parts) {
        const double lx =
            part.center.x() + part.swing_m * std::sin(st.phase_rad + part.swing_phase_rad);
        const double ly = part.center.y();
        Primitive p;
        p.shape = part.shape;
        p.center = {st.pose.x + c * lx - sn * ly, st.pose.y + sn * lx + c * ly,
                    z0 + part.center.z()};
        p.half = part.half;
        p.set_yaw(st.pose.yaw_rad + part.yaw_rad);
        p.class_id = part.class_id;
        p.instance = agent.id;
        p.material = part.material;
        out.push_back(p);
    }
}

Eigen::Vector2d World::velocity_world(const Agent& agent, std::size_t frame) const {
    const AgentState& st = agent.state(frame);
    return st.speed_mps * Eigen::Vector2d(std::cos(st.pose.yaw_rad), std::sin(st.pose.yaw_rad));
}

}  // namespace zopp::synth
