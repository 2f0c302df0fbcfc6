// SPDX-License-Identifier: MIT
// One frame of the synthetic sequence with all of its ground truth, in memory. Writing it to disk
// is the pipeline's business (commands/synth_writer), so this library stays pure.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/synth/camera_render.hpp"
#include "zopp/synth/scene.hpp"
#include "zopp/synth/world.hpp"

namespace zopp::synth {

/// A thing's box in one frame, in that frame's vehicle frame.
struct FrameBox {
    std::uint32_t track_id = 0;
    core::Box3 box;
    std::uint32_t num_points = 0;  ///< LiDAR points labelled with this instance
    std::uint8_t difficulty = 1;   ///< 2 (Waymo L2) if num_points <= 5, else 1
};

/// Parallax occlusion: LiDAR points that project into a camera's mask of another object which
/// is nearer to the camera than the point, so the camera cannot see the point. The LiDAR sits
/// higher than the cameras and sees over and around foreground objects.
struct ParallaxStats {
    std::size_t points = 0;        ///< over all cameras (a point seen by two counts twice)
    std::size_t thing_points = 0;  ///< of those, points of another thing (not stuff)
    std::array<std::size_t, 5> per_camera{};
};

struct FrameStats {
    std::size_t lidar_rays = 0;
    std::size_t lidar_points = 0;
    std::size_t boxes = 0;
    std::size_t boxes_with_points = 0;
    ParallaxStats parallax;
};

struct SynthFrame {
    core::Frame frame;                     ///< pose, one LiDAR cloud, five RGB images
    std::vector<core::PointLabel> labels;  ///< per LiDAR point
    std::vector<FrameBox> boxes;           ///< things within truth.box_range_m or with points
    std::vector<CameraView> views;         ///< per camera: image, masks, ranges
    core::OccupancyGrid occupancy;
    FrameStats stats;
};

/// The per-sequence ray tables for rendering (one per camera), computed once.
[[nodiscard]] std::vector<std::vector<Eigen::Vector3f>> camera_ray_tables(const World& world);

/// Renders frame `index` of the world with every ground truth.
[[nodiscard]] SynthFrame generate_frame(const World& world,
                                        std::size_t index,
                                        const std::vector<std::vector<Eigen::Vector3f>>& rays);

/// Parallax-occluded LiDAR points of a frame: a point counts for a camera if it projects onto a
/// mask pixel of another object that is nearer than the point by margin_m, and the exact
/// segment from the camera to the point is blocked by that object (so mask edges, where the
/// pixel centre's ray and the point's ray part, do not count).
[[nodiscard]] ParallaxStats count_parallax(const Scene& scene,
                                           const core::PointCloud& cloud,
                                           const std::vector<core::PointLabel>& labels,
                                           const std::vector<CameraView>& views,
                                           double margin_m);

}  // namespace zopp::synth
