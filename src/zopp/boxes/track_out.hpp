// SPDX-License-Identifier: MIT
// What a track's interpretation writes: its boxes (in each frame's vehicle frame), their scores,
// the heading of objects that never moved, and its counts. Pure.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "zopp/boxes/interpret.hpp"
#include "zopp/core/box.hpp"

namespace zopp::boxes::detail {

struct TrackOut {
    core::Track track;
    BoxesCounts counts;
};

/// A world-frame box appended to the track in `frame_index` (its vehicle frame).
void emit_world_box(TrackOut& out,
                    const core::Box3& box_world,
                    const FrameContext& frame,
                    std::size_t frame_index,
                    std::size_t num_points,
                    double score);

/// score = (1 - e^(-points/scale)) (1 - e^(-frames/scale)), in [0.01, 1].
double score_of(std::size_t points, std::size_t frames, const BoxesConfig& config);

// The heading to give a static object (or a dynamic one that never moved): vehicles park along
// the street facing the traffic of their side; with right-hand traffic an object right of the
// ego's path faces the ego's way, one left of it faces the other way. Only APH depends on it.
double static_heading(double long_yaw_world,
                      const Eigen::Vector2d& center_world,
                      const FrameContext& frame);

}  // namespace zopp::boxes::detail
