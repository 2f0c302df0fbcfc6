// SPDX-License-Identifier: MIT
// Occ3D-style ground truth for one frame, in its vehicle frame: semantics from the solids
// themselves (a voxel takes the class of the solid that contains its centre; thin solids are
// sampled 3 x 3 x 3 per voxel so poles and sign plates are not lost; things win over stuff),
// mask_lidar from the voxels the LiDAR rays crossed up to their returns, mask_camera from the
// voxels the camera rays crossed up to the first surface, and the velocity of moving things.
#pragma once

#include <vector>

#include "zopp/core/occupancy_grid.hpp"
#include "zopp/synth/camera_render.hpp"
#include "zopp/synth/lidar.hpp"
#include "zopp/synth/scene.hpp"

namespace zopp::synth {

[[nodiscard]] core::OccupancyGrid occupancy_truth(
    const Scene& scene,
    const LidarSweep& sweep,
    const std::vector<CameraView>& views,
    const std::vector<std::vector<Eigen::Vector3f>>& rays);

}  // namespace zopp::synth
