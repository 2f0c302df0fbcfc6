// SPDX-License-Identifier: MIT
// Moving objects and their flow (paper 3.4: the flow of a voxel is the velocity of the object
// it belongs to). Each moving track gets its own map of surfels in its box frame; its boxes are
// kept per frame with the velocity over the ground, and the boxes of every vehicle (moving or
// not) are kept for filling their hidden inside.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/occupancy/surfel.hpp"

namespace zopp::occupancy::detail {

/// A moving track's box in one frame.
struct FrameBox {
    std::uint32_t map = 0;  ///< 1-based index into the moving tracks
    core::Box3 box;
    core::SE3 T_box_vehicle;
    Eigen::Vector2d velocity_world_mps = Eigen::Vector2d::Zero();
};

/// A vehicle's box in one frame, whose hidden inside is filled.
struct FillBox {
    core::Box3 box;
    std::uint8_t cls = 0;
    std::int32_t moving_box = -1;  ///< index into the frame's FrameBoxes, for the flow
};

struct MovingTrack {
    core::ClassId cls = core::ClassId::kUnlabeled;
    std::vector<Surfel> surfels;  ///< box frame, sorted by cell key (filled by finalize)
};

/// The tracks laid out per frame.
struct TrackLayout {
    std::vector<std::vector<FrameBox>> boxes_by_frame;
    std::vector<std::vector<FillBox>> fill_boxes_by_frame;
    std::vector<MovingTrack> moving;        ///< index map - 1
    std::vector<std::uint32_t> moving_ids;  ///< sorted track ids of the moving tracks
};

/// Throws std::invalid_argument on more than 65535 moving tracks or a moving box beyond the
/// sequence.
[[nodiscard]] TrackLayout lay_out_tracks(const std::vector<core::FramePose>& poses,
                                         const std::vector<core::Track>& tracks);

/// The flow of each moving box of a frame in that frame's vehicle frame (x, y; m/s).
[[nodiscard]] std::vector<Eigen::Vector2f> box_flows(const std::vector<FrameBox>& boxes,
                                                     const core::SE3& T_vehicle_world);

/// Sets voxel v's flow.
inline void set_flow(core::OccupancyGrid& grid, std::size_t v, const Eigen::Vector2f& flow) {
    grid.flow[2 * v] = flow.x();
    grid.flow[2 * v + 1] = flow.y();
}

}  // namespace zopp::occupancy::detail
