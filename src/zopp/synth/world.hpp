// SPDX-License-Identifier: MIT
// The procedural world of a scenario and a seed: the street, its static stuff (buildings,
// vegetation), every thing object (vehicles, pedestrians, cyclists, poles, signs, lights, cones)
// with its pose at every frame, the ego's drive and the sensor calibration. Deterministic: the
// same scenario and seed give the same world, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/synth/objects.hpp"
#include "zopp/synth/primitive.hpp"
#include "zopp/synth/scenario.hpp"
#include "zopp/synth/street.hpp"
#include "zopp/synth/trajectory.hpp"

namespace zopp::synth {

/// An agent's state in one frame: pose on the ground, speed along its heading, walking phase.
struct AgentState {
    Pose2 pose;
    double speed_mps = 0.0;
    double phase_rad = 0.0;
};

/// A thing object: one track. Static objects have a single state for every frame.
struct Agent {
    std::uint32_t id = 0;  ///< the track id, > 0
    ObjectModel model;
    core::MotionState motion = core::MotionState::kStatic;
    std::vector<AgentState> states;  ///< one per frame, or one for a static object

    [[nodiscard]] const AgentState& state(std::size_t frame) const {
        return states[states.size() == 1 ? 0 : frame];
    }
};

struct World {
    Scenario scenario;
    std::uint64_t seed = 0;
    std::size_t frame_count = 0;
    StreetLayout street{StreetConfig{}};
    std::vector<Primitive> stuff;  ///< buildings, trees, bushes, in the world frame
    std::vector<Agent> agents;     ///< agents[i].id == i + 1
    std::vector<core::FramePose> ego_poses;
    core::SequenceInfo sensors;  ///< one LiDAR, five cameras, frame count and rate

    /// The agent's box in the world frame at a frame.
    [[nodiscard]] core::Box3 box_world(const Agent& agent, std::size_t frame) const;
    /// The agent's primitives in the world frame at a frame, appended to out.
    void agent_primitives(const Agent& agent, std::size_t frame, std::vector<Primitive>& out) const;
    /// The agent's velocity over the ground in the world frame (m/s), at a frame.
    [[nodiscard]] Eigen::Vector2d velocity_world(const Agent& agent, std::size_t frame) const;
};

/// The camera names, in sequence.json order.
inline constexpr const char* kCameraNames[5] = {"FRONT", "FRONT_LEFT", "FRONT_RIGHT", "SIDE_LEFT",
                                                "SIDE_RIGHT"};

/// The sensor layout of a scenario (frame_count from the scenario).
[[nodiscard]] core::SequenceInfo make_sensors(const Scenario& scenario);

/// Generates the world. The scenario must be valid (validate_scenario).
[[nodiscard]] World generate_world(const Scenario& scenario, std::uint64_t seed);

}  // namespace zopp::synth
