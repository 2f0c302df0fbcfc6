// SPDX-License-Identifier: MIT
// The grid decode of one frame (paper 3.4: the fused scene rendered into the frame's Occ3D grid),
// as named steps over a workspace of per-voxel arrays. decode_frame (decode.cpp) runs them in
// order; each step's file says what it decides.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/occupancy/flow.hpp"
#include "zopp/occupancy/fusion.hpp"
#include "zopp/occupancy/occupancy.hpp"
#include "zopp/occupancy/rays.hpp"

namespace zopp::occupancy::detail {

/// The finished scene: what every decode reads.
struct Scene {
    OccupancyConfig config;
    core::GridSpec spec;
    core::SequenceInfo info;
    std::vector<core::FramePose> poses;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< world cells are relative to this
    TrackLayout tracks;
    std::vector<CameraRays> cameras;
};

/// The scene of a sequence before any frame is fused (scene.cpp). Throws std::invalid_argument
/// on a bad config (validate) or bad tracks (lay_out_tracks).
[[nodiscard]] Scene make_scene(const OccupancyConfig& config,
                               const core::SequenceInfo& info,
                               const std::vector<core::FramePose>& poses,
                               const std::vector<core::Track>& tracks);

/// What fusing frame `frame` of the scene needs (scene.cpp).
[[nodiscard]] FusionFrame fusion_frame(const Scene& scene, std::size_t frame);

/// A surfel placed in the frame's vehicle frame: a candidate for the voxel holding its mean.
struct Candidate {
    Eigen::Vector3f mean;
    Eigen::Vector3f outward;
    Eigen::Matrix3f covariance;
    std::uint32_t hits = 0;
    std::uint32_t votes = 0;
    std::int32_t next = -1;  ///< the voxel's next candidate (lower index), -1 at the end
    std::uint32_t voxel = 0;
    std::uint32_t box = 0;  ///< 0 = static, else 1 + index into the frame's boxes
    std::uint8_t cls = 0;
    bool valid = false;  ///< inside the grid
};

/// One frame's moving boxes as the decode needs them.
struct FrameBoxes {
    const std::vector<FrameBox>* boxes = nullptr;
    std::vector<core::ClassId> track_cls;  ///< per box: its track's class
    std::vector<Eigen::Vector2f> flow;     ///< per box: vehicle frame, m/s
};

/// Where a surface whose voxel centre lay outside the solid puts its occupancy: the voxel
/// behind it (-1: none), with the class and the box (0 = static) it carries.
struct Behind {
    std::vector<std::int32_t> target;
    std::vector<std::uint8_t> cls;
    std::vector<std::uint32_t> box;
};

/// The decoder's per-voxel arrays, kept between frames (no page faults, no allocation in the
/// loops).
struct Workspace {
    std::vector<Candidate> candidates;
    std::vector<std::int32_t> head;  ///< per voxel: its last candidate, -1 if none
    StaticSurfaces surfaces;
    LidarEvidence lidar;
    Behind behind;
    std::vector<std::uint8_t> ground;  ///< per voxel: a ground surface passes here
};

// candidates.cpp
/// Every world surfel of the tiles the grid overlaps (world_tiles: their surfels, in tile
/// order), and every moving object's surfels at its box of this frame, placed in the vehicle
/// frame; linked into per-voxel lists (in candidate order: deterministic).
void place_candidates(const Scene& scene,
                      std::span<const std::span<const Surfel>> world_tiles,
                      const core::SE3& T_world_vehicle,
                      const FrameBoxes& boxes,
                      const core::OccupancyGrid& grid,
                      Workspace& work);
/// Where each voxel's static surface is (for carving).
void find_static_surfaces(std::size_t voxels, Workspace& work);

// decide.cpp
/// Each voxel with candidates decides itself: the class, the flow, a ground mark, or the voxel
/// behind it.
void decide_voxels(const OccupancyConfig& config,
                   const FrameBoxes& boxes,
                   Workspace& work,
                   core::OccupancyGrid& grid);
/// Surfaces whose voxel centre lay outside the solid occupy the voxel behind.
void occupy_behind(const FrameBoxes& boxes, const Workspace& work, core::OccupancyGrid& grid);

// fill.cpp
/// The hidden inside of vehicle boxes, space above facades, gaps in the ground, and everything
/// below a ground surface.
void fill_vehicle_boxes(const std::vector<FillBox>& fills,
                        double shrink_m,
                        const FrameBoxes& boxes,
                        const Workspace& work,
                        core::OccupancyGrid& grid);
void extend_buildings(const LidarEvidence& lidar, core::OccupancyGrid& grid);
void fill_ground_gaps(int steps, std::vector<std::uint8_t>& ground, core::OccupancyGrid& grid);
void fill_below_ground(const std::vector<std::uint8_t>& ground, core::OccupancyGrid& grid);

// decode.cpp
/// world_tiles: the surfels of the tiles of grid_tiles(frame's pose) that hold any, in (x, y)
/// order, each sorted by cell key (tile_spans, or the streamed world's).
[[nodiscard]] core::OccupancyGrid decode_frame(const Scene& scene,
                                               std::span<const std::span<const Surfel>> world_tiles,
                                               std::size_t frame,
                                               std::span<const core::PointCloud> clouds,
                                               Workspace& work,
                                               DecodeProfile* profile);

}  // namespace zopp::occupancy::detail
