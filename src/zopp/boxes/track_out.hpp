// SPDX-License-Identifier: MIT
// What a track's interpretation writes: its boxes (in each frame's vehicle frame), their scores,
// the heading of objects that never moved, and its counts. Pure.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/interpret.hpp"
#include "zopp/core/box.hpp"

namespace zopp::boxes::detail {

// What the extensions (extension.hpp) need of a boxed track until the frames' returns are read
// again: the boxes stage reads them in a second pass over the frames (BoxesInterpretation) rather
// than holding every frame's obstacle index. Empty (kind kNone) where no extension applies.
struct ExtensionPlan {
    enum class Kind { kNone, kStatic, kDynamic };
    Kind kind = Kind::kNone;
    std::vector<std::size_t> observed;  ///< the track's frames, increasing
    /// static: the world box and its score, tested in every frame it was not observed in.
    core::Box3 static_box_world;
    double static_score = 0.0;
    /// dynamic: the world box per observed frame; the end velocities (smoothed); centred
    /// placement (body_centred classes).
    std::vector<core::Box3> world_boxes;
    Eigen::Vector2d first_velocity_mps = Eigen::Vector2d::Zero();
    bool centred = false;
    /// The forward chain after the last observation, advanced one frame at a time as the frames
    /// arrive in order: the last located box, its time, the misses in a row.
    struct Chain {
        core::Box3 last;
        double t_last_s = 0.0;
        Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
        std::size_t misses = 0;
        bool done = false;
    };
    Chain forward;
};

struct TrackOut {
    core::Track track;
    BoxesCounts counts;
    ExtensionPlan extension;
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
