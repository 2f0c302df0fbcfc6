// SPDX-License-Identifier: MIT
// Boxes in frames where a track has no points (BoxesConfig::static_extend, dynamic_extend_*):
// the 2D stage missed the object (far, small, hidden from the cameras) but the LiDAR did not.
// A static box is kept where the frame's returns fill it; a dynamic one is carried on at its
// velocity, or interpolated across a gap, and moved onto the returns near it. Pure.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/smoothing.hpp"
#include "zopp/boxes/track_out.hpp"
#include "zopp/core/box.hpp"

namespace zopp::boxes::detail {

// The extensions' test of a box in a frame without labels (BoxesConfig::extend_*): the frame's
// returns within extend_margin_m of the box's footprint and more than extend_clearance_m above
// its bottom (so that the road under it does not count).
double extension_floor_m(const core::Box3& box_vehicle, const BoxesConfig& config);
std::size_t returns_in_box(const core::Box3& box_vehicle,
                           const FrameContext& f,
                           const BoxesConfig& config);
std::size_t extension_min_returns(const BoxesConfig& config);

// Where on its path a dynamic object is in a frame without its labels: the predicted world box
// moved onto the frame's LiDAR returns near it (within dynamic_search_margin_m of its footprint,
// above the clearance), keeping the faces those returns show and extending away from the sensor
// as the refit with the anchor does (centred: on the returns, for body_centred classes). nullopt
// with too few returns.
struct Located {
    core::Box3 box_world;
    std::size_t returns = 0;
};
std::optional<Located> locate_on_returns(const core::Box3& predicted_world,
                                         const FrameContext& f,
                                         bool centred,
                                         const BoxesConfig& config,
                                         Scratch& s);

// The dynamic extension (BoxesConfig::dynamic_extend_frames). The 2D stage misses a car while it
// is far and small, or for a few frames behind another; the LiDAR does not. Into the frames
// before the track's first observation and after its last, the box is carried on at the end's
// smoothed velocity and moved onto the returns near it (locate_on_returns), each located box
// the start of the next prediction, up to the configured number of frames and until two
// frames in a row have too few returns; into the frames of a gap between two observations,
// the box is interpolated between them and located the same way.
void extend_dynamic(const TrackPoints& track,
                    const SmoothedTrajectory& smooth,
                    const std::vector<core::Box3>& world_boxes,
                    std::span<const FrameContext> frames,
                    const BoxesConfig& config,
                    Scratch& s,
                    TrackOut& out);

}  // namespace zopp::boxes::detail
