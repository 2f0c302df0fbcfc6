// SPDX-License-Identifier: MIT
// Occ3D occupancy metrics (Occ3D projects/mmdet3d_plugin/datasets/occ_metrics.py Metric_mIoU):
// one confusion matrix over all frames and the voxels of the ground truth's camera mask; IoU per
// class = diag / (row + col - diag); mIoU = mean over the occupied classes that occur (free is
// not averaged, as in Occ3D). Ground-truth voxels that are occupied with an unknown class (255)
// are ignored; a prediction of 255 on a labeled voxel is a miss for its class. Flow end-point
// error: the mean |flow_pred - flow_gt| (m/s) over camera-visible voxels that are occupied and
// moving (|flow_gt| > 0) in the ground truth.
#pragma once

#include <array>
#include <cstdint>

#include "zopp/core/occupancy_grid.hpp"
#include "zopp/eval/segmentation.hpp"

namespace zopp::eval {

struct OccupancyAccumulator {
    ConfusionMatrix confusion;  ///< class 0 = free
    /// Per ground-truth class: voxels predicted 255 (occupied, class unknown), counted as misses.
    std::array<std::uint64_t, core::kNumClasses> unknown_misses{};
    double flow_error_sum = 0.0;
    std::uint64_t flow_voxels = 0;
};

struct OccupancyMetrics {
    std::array<ClassIoU, core::kNumClasses> per_class;  ///< index = class id; 0 = free
    double miou = 0.0;
    double flow_epe = 0.0;
    std::uint64_t flow_voxels = 0;
};

/// Adds one frame. The grids must have the same dimensions (std::invalid_argument otherwise).
void accumulate_occupancy(const core::OccupancyGrid& gt,
                          const core::OccupancyGrid& pred,
                          OccupancyAccumulator& accumulator);

[[nodiscard]] OccupancyMetrics occupancy_metrics(const OccupancyAccumulator& accumulator);

}  // namespace zopp::eval
