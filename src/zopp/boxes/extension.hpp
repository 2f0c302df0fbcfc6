// SPDX-License-Identifier: MIT
// Boxes in frames where a track has no points (BoxesConfig::static_extend, dynamic_extend_*):
// the 2D stage missed the object (far, small, hidden from the cameras) but the LiDAR did not.
// A static box is kept where the frame's returns fill it; a dynamic one is carried on at its
// velocity, or interpolated across a gap, and moved onto the returns near it. The tracks are
// boxed first and their extensions planned (ExtensionPlan); the frames' returns are then read in
// frame order and each track extended into them (extend_into), so that only a bounded window of
// frames' obstacle indexes is held (extension_window_frames). Pure.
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
                           const ObstacleIndex& returns,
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
                                         const ObstacleIndex& returns,
                                         bool centred,
                                         const BoxesConfig& config,
                                         Scratch& s);

// The static extension (BoxesConfig::static_extend): the static track's world box, tested in
// every frame it was not observed in; kept where the frame's returns fill it.
void plan_static_extension(const TrackPoints& track,
                           const core::Box3& box_world,
                           double score,
                           const BoxesConfig& config,
                           TrackOut& out);

// The dynamic extension (BoxesConfig::dynamic_extend_frames). The 2D stage misses a car while it
// is far and small, or for a few frames behind another; the LiDAR does not. Into the frames
// before the track's first observation and after its last, the box is carried on at the end's
// smoothed velocity and moved onto the returns near it (locate_on_returns), each located box
// the start of the next prediction, up to the configured number of frames and until two
// frames in a row have too few returns (or a frame has no returns at all); into the frames of a
// gap between two observations, the box is interpolated between them and located the same way.
void plan_dynamic_extension(const TrackPoints& track,
                            const SmoothedTrajectory& smooth,
                            const std::vector<core::Box3>& world_boxes,
                            std::span<const FrameContext> frames,
                            const BoxesConfig& config,
                            TrackOut& out);

// The frames' obstacle indexes held while the frames [first, last) are extended into: those from
// first - before on (the chain before a track's first observation runs backwards, once the frame
// just before it has arrived).
struct ReturnsWindow {
    std::size_t first = 0;                        ///< frame of index[0]
    std::span<const ObstacleIndex* const> index;  ///< consecutive frames from `first`
    [[nodiscard]] const ObstacleIndex& at(std::size_t frame) const;
};
/// How many frames before a block the window must hold: the backward chain's reach.
[[nodiscard]] std::size_t extension_window_frames(const BoxesConfig& config);

// The planned extensions into the frames [first, last) (each frame once, in frame order over
// the calls): the located boxes appended to out.track (unsorted; sort_boxes puts them in frame
// order). window holds at least the frames [first - extension_window_frames, last).
void extend_into(std::span<const FrameContext> frames,
                 const ReturnsWindow& window,
                 std::size_t first,
                 std::size_t last,
                 const BoxesConfig& config,
                 Scratch& s,
                 TrackOut& out);

/// The track's boxes in frame order (one box a frame).
void sort_boxes(TrackOut& out);

}  // namespace zopp::boxes::detail
