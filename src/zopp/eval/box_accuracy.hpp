// SPDX-License-Identifier: MIT
// Box accuracy of one detection group, for measuring the boxes stage (docs/boxes.md): AP on 3D
// and BEV IoU at two thresholds, recall at BEV centre distances, and the median errors (pred
// minus truth) of the boxes matched to a truth box, per points-in-box bucket. Pure.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "zopp/core/labels.hpp"

namespace zopp::eval {

/// Points-in-truth-box buckets: [0, 50), [50, 200), [200, inf) points, and all boxes.
inline constexpr std::array<std::size_t, 2> kPointBucketEdges{50, 200};
inline constexpr std::size_t kAllBuckets = 3;

struct BoxErrors {
    double length_m = 0.0, width_m = 0.0, height_m = 0.0;
    double bottom_m = 0.0, top_m = 0.0;
    double yaw_deg = 0.0;  ///< of the box axis (mod 180, in [-90, 90])
};

struct BucketAccuracy {
    std::size_t num_gt = 0;
    /// Waymo AP over every truth box with points; a bucket's AP counts the truth boxes of the
    /// bucket, those of the others as don't care, and leaves out the predictions whose nearest
    /// truth box (within 2 m) is another bucket's.
    double ap3d_07 = 0.0, ap3d_05 = 0.0;
    double bev_07 = 0.0, bev_05 = 0.0;
    double recall_1m = 0.0, recall_2m = 0.0;  ///< BEV centre distance, one-to-one per frame
    std::size_t matched = 0;                  ///< truth boxes with a prediction within 2 m
    BoxErrors median;                         ///< over the matched boxes
    double yaw_over_30 = 0.0;                 ///< share of matched boxes with |yaw error| > 30 deg
};

/// [bucket 0, 1, 2, all].
using GroupAccuracy = std::array<BucketAccuracy, 4>;

/// truth and predictions: boxes in their frames' vehicle frames. Only boxes of classes whose
/// detection group is `group` count; truth boxes without points are left out (don't care).
[[nodiscard]] GroupAccuracy box_accuracy(const std::vector<core::Track>& truth,
                                         const std::vector<core::Track>& predictions,
                                         const std::string& group);

/// The bucket of a truth box with this many points (0, 1 or 2).
[[nodiscard]] std::size_t point_bucket(std::size_t num_points);

}  // namespace zopp::eval
