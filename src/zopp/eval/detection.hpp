// SPDX-License-Identifier: MIT
// Waymo-style 3D detection metrics for one detection group (waymo-open-dataset
// metrics/detection_metrics.cc): Hungarian matching on 3D IoU at the group's threshold, redone
// at 101 score cut-offs, AP and APH with Waymo's interpolation, for difficulty levels L1 and L2
// and for the range shards [0, 30), [30, 50), [50, inf) m (3D centre distance; as in Waymo's
// RANGE breakdown, predictions and ground truth are sharded by their own centres and matched
// within the shard).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "zopp/core/box.hpp"

namespace zopp::eval {

/// A box to evaluate, in its frame's vehicle frame.
struct EvalBox {
    core::Box3 box;
    double score = 1.0;           ///< predictions; ground truth is 1
    std::uint8_t difficulty = 1;  ///< ground truth: 1 (L1) or 2 (L2)
    std::uint32_t track_id = 0;   ///< for tracking metrics
};

/// The ground truth and predictions of one group in one frame.
struct FrameBoxes {
    std::vector<EvalBox> gt;
    std::vector<EvalBox> pred;
    /// Don't-care ground truth: objects no LiDAR point sees. Waymo drops them and so counts a
    /// prediction on them as a false positive; zopp by default treats them as KITTI treats
    /// DontCare: a prediction that overlaps one (and no real ground truth) is neither a true
    /// nor a false positive. Leave empty for Waymo's exact rule.
    std::vector<EvalBox> ignore{};
};

/// Per prediction: does it overlap a don't-care box at the threshold while overlapping no real
/// ground truth at it? similarity is IoU (higher is closer).
[[nodiscard]] std::vector<char> ignorable_predictions(const FrameBoxes& frame, double threshold);

struct DetectionConfig {
    double iou_threshold = 0.7;   ///< vehicle 0.7, others 0.5 (Waymo's official values)
    int num_score_cutoffs = 101;  ///< 0.00, 0.01, ..., 1.00
    double recall_delta = 0.05;   ///< Waymo's desired_recall_delta
};

struct LevelMetrics {
    double ap = 0.0;
    double aph = 0.0;
    double recall = 0.0;  ///< at the lowest score cut-off (all predictions)
    std::size_t num_gt = 0;
    /// The precision/recall curve AP integrates: one point per score cut-off, lowest first
    /// (precision 1 where recall is 0, Waymo's convention); empty when num_gt is 0.
    std::vector<double> curve_precision{};
    std::vector<double> curve_recall{};
};

inline constexpr std::array<double, 3> kRangeShardStarts_m{0.0, 30.0, 50.0};

struct DetectionMetrics {
    std::array<LevelMetrics, 2> level;                 ///< [L1, L2]
    std::array<std::array<LevelMetrics, 2>, 3> range;  ///< [shard][level]
};

/// Per frame the IoU matrix is computed once; matching is split into the connected components
/// of the overlap graph (pairs at or above the threshold), and each component is matched once
/// per distinct prediction subset instead of once per cut-off: same result, far less work.
[[nodiscard]] DetectionMetrics evaluate_detection(const std::vector<FrameBoxes>& frames,
                                                  const DetectionConfig& config);

/// The range shard of a box centre (0, 1 or 2).
[[nodiscard]] std::size_t range_shard(const Eigen::Vector3d& center);

}  // namespace zopp::eval
