// SPDX-License-Identifier: MIT
// Boxes interpreted through one set of poses, written through another (docs/boxes.md, "Poses
// with a poor z"). The boxes stage may fuse its frames through levelled poses
// (ground/pose_level.hpp) so that a static object's frames agree; the log's own world (its
// original poses, in which its truth and every other consumer live) is what boxes.json speaks
// of. A box in frame f's vehicle frame, interpreted with pose T_used[f], is the world box
// T_used[f] * box; written through T_out[f] it is T_out[f]^-1 * T_used[f] * box: the same world
// box in the log's world. Pure.
#pragma once

#include <span>

#include "zopp/core/labels.hpp"
#include "zopp/core/se3.hpp"

namespace zopp::boxes {

/// Every box of `tracks` (in the vehicle frame of its frame under T_world_vehicle_used) is
/// re-expressed so that its world box under T_world_vehicle_out is unchanged. Throws
/// std::invalid_argument if the spans differ in length or a box's frame is out of range.
void reexpress_boxes(std::span<core::Track> tracks,
                     std::span<const core::SE3> T_world_vehicle_used,
                     std::span<const core::SE3> T_world_vehicle_out);

}  // namespace zopp::boxes
