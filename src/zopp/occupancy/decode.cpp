// SPDX-License-Identifier: MIT
#include "zopp/occupancy/decode.hpp"

#include <chrono>
#include <utility>

namespace zopp::occupancy::detail {
namespace {

// Times the steps of one decode into a profile (if any).
class StepTimer {
  public:
    explicit StepTimer(DecodeProfile* profile) : profile_(profile) {}
    void lap(const char* step) {
        if (profile_ == nullptr) return;
        const auto now = std::chrono::steady_clock::now();
        profile_->add(step, std::chrono::duration<double>(now - last_).count());
        last_ = now;
    }

  private:
    DecodeProfile* profile_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

FrameBoxes frame_boxes(const Scene& scene, std::size_t frame, const core::SE3& T_vehicle_world) {
    FrameBoxes boxes;
    boxes.boxes = &scene.tracks.boxes_by_frame[frame];
    for (const FrameBox& b : *boxes.boxes)
        boxes.track_cls.push_back(scene.tracks.moving[b.map - 1].cls);
    boxes.flow = box_flows(*boxes.boxes, T_vehicle_world);
    return boxes;
}

}  // namespace

core::OccupancyGrid decode_frame(const Scene& scene,
                                 std::span<const std::span<const Surfel>> world_tiles,
                                 std::size_t frame,
                                 std::span<const core::PointCloud> clouds,
                                 Workspace& work,
                                 DecodeProfile* profile) {
    StepTimer timer(profile);
    const OccupancyConfig& config = scene.config;
    const core::SE3& T_world_vehicle = scene.poses[frame].T_world_vehicle;
    const FrameBoxes boxes = frame_boxes(scene, frame, T_world_vehicle.inverse());
    core::OccupancyGrid grid = core::OccupancyGrid::empty(scene.spec);
    timer.lap("setup");
    place_candidates(scene, world_tiles, T_world_vehicle, boxes, grid, work);
    timer.lap("candidates");
    find_static_surfaces(grid.num_voxels(), work);
    timer.lap("static_surfaces");
    trace_lidar(scene.info.lidars, clouds, work.surfaces,
                static_cast<std::uint32_t>(config.carve_min_passes),
                static_cast<float>(0.5 * config.world_voxel_m), grid, work.lidar);
    timer.lap("lidar_rays");
    decide_voxels(config, boxes, work, grid);
    occupy_behind(boxes, work, grid);
    timer.lap("decide");
    fill_vehicle_boxes(scene.tracks.fill_boxes_by_frame[frame], config.box_fill_shrink_m, boxes,
                       work, grid);
    if (config.extend_buildings) extend_buildings(work.lidar, grid);
    fill_ground_gaps(config.ground_fill_steps, work.ground, grid);
    fill_below_ground(work.ground, grid);
    timer.lap("fill");
    trace_cameras(scene.cameras, grid);
    timer.lap("camera_rays");
    return grid;
}

}  // namespace zopp::occupancy::detail
