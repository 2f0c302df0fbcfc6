// SPDX-License-Identifier: MIT
// Poses with a poor z (docs/lift.md "Poses with a poor z"). nuScenes ego poses have z = 0 by
// definition and keep the road's pitch and roll, so a drive up a 3 % grade puts each frame's road
// at another world height: fusing frames in the world frame smears a parked car vertically
// (issue 17: 1.3 m over 11 frames). The LiDAR sees the road in every frame, so the frames are
// registered through it: each frame f gets a correction z' = z + dz_f + a_f x + b_f y (x, y in
// its vehicle frame: a lift and a small pitch / roll) that makes the frames' ground agree where
// they overlap in the world, in one linear least-squares solve over all frames (the fused ground
// is the mean of the corrected frames' ground in each world cell, eliminated from the normal
// equations), then once more without the observations whose residual is an outlier.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "zopp/core/se3.hpp"
#include "zopp/ground/ground_model.hpp"

namespace zopp::ground {

struct PoseLevelConfig {
    /// Cells of a frame's ground used, out to this range: beyond it a small attitude error
    /// grows (0.5 degrees is 0.35 m at 40 m) and the ground is sampled by few rings.
    double radius_m = 40.0;
    /// World cell in which frames' ground heights are compared: twice the ground model's cell,
    /// so that frames whose cells straddle a boundary still meet.
    double world_cell_m = 2.0;
    /// Solve for the frames' pitch and roll too (false: a height offset per frame only).
    bool tilt = true;
    /// An observation whose residual exceeds this many robust standard deviations (1.4826 MAD)
    /// after the first solve is dropped for the second: a moving object taken for ground.
    double outlier_sigmas = 3.0;
    /// The poses are corrected only where the frames' ground disagrees by more than this (RMS
    /// about the fused ground): twice a LiDAR's range noise (2-3 cm). Below it the poses are
    /// already consistent (a synthetic drive, a log with a good INS) and are left exactly alone.
    double apply_above_m = 0.05;
};

struct PoseLevelResult {
    std::vector<core::SE3> T_world_vehicle;  ///< corrected poses, one per frame
    std::vector<double> dz_m;                ///< per frame: the height correction at the origin
    std::vector<double> pitch_rad;           ///< per frame: the added pitch (about vehicle y)
    std::vector<double> roll_rad;            ///< per frame: the added roll (about vehicle x)
    double rms_before_m = 0.0;  ///< RMS of the frames' ground heights about the cells' means
    double rms_after_m = 0.0;
    std::size_t observations = 0;  ///< (frame, world cell) pairs used in the final solve
    bool applied = false;          ///< false: rms_before_m <= apply_above_m, poses unchanged
};

/// A frame's ground for level_poses: from its points (vehicle frame) within config.radius_m,
/// points with an instance id or a thing class excluded (labels empty or one per point).
[[nodiscard]] GroundModel build_level_ground(std::span<const core::PointXYZI> points,
                                             std::span<const core::PointLabel> labels,
                                             const PoseLevelConfig& config);

/// grounds[f] is frame f's ground in its vehicle frame, T_world_vehicle[f] its pose. Frames
/// whose ground is empty or overlaps no other frame get no correction. The corrections have
/// zero mean over the frames (the world's height datum is the poses' own). Throws
/// std::invalid_argument if the spans differ in length.
[[nodiscard]] PoseLevelResult level_poses(std::span<const GroundModel> grounds,
                                          std::span<const core::SE3> T_world_vehicle,
                                          const PoseLevelConfig& config);

}  // namespace zopp::ground
