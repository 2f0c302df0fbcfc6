// SPDX-License-Identifier: MIT
// Per-point semantic segmentation: per-class IoU and mIoU from one confusion matrix over all
// frames (waymo-open-dataset metrics/segmentation_metrics.cc). Points whose ground truth is
// unlabeled are ignored; a labeled point predicted unlabeled is a miss for its class. A class
// enters the mean only if it occurs in the ground truth or the prediction (Waymo scores a class
// absent from both as 1.0, which would inflate the mean with classes a scene does not have).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "zopp/core/labels.hpp"
#include "zopp/core/taxonomy.hpp"

namespace zopp::eval {

/// Rows: ground-truth class id, columns: predicted class id (0 = unlabeled).
struct ConfusionMatrix {
    std::array<std::array<std::uint64_t, core::kNumClasses>, core::kNumClasses> counts{};

    void add(std::uint16_t gt_class, std::uint16_t pred_class) { ++counts[gt_class][pred_class]; }
    void merge(const ConfusionMatrix& other);
};

struct ClassIoU {
    bool present = false;  ///< the class occurs in ground truth or prediction
    double iou = 0.0;
};

struct SegmentationMetrics {
    std::array<ClassIoU, core::kNumClasses> per_class;  ///< index = class id; 0 unused
    double miou = 0.0;
    std::uint64_t num_points = 0;  ///< points with labeled ground truth
};

/// Adds one frame: gt and pred have one label per point; in_scope (optional, same length)
/// selects the points to score (e.g. those inside a camera's field of view).
void accumulate_segmentation(std::span<const core::PointLabel> gt,
                             std::span<const core::PointLabel> pred,
                             std::span<const std::uint8_t> in_scope,
                             ConfusionMatrix& confusion);

/// IoU_c = TP / (TP + FP + FN), with unlabeled predictions counted as misses only.
[[nodiscard]] SegmentationMetrics segmentation_metrics(const ConfusionMatrix& confusion);

}  // namespace zopp::eval
