// SPDX-License-Identifier: MIT
#include "zopp/eval/segmentation.hpp"

#include <stdexcept>

namespace zopp::eval {

void ConfusionMatrix::merge(const ConfusionMatrix& other) {
    for (std::size_t r = 0; r < core::kNumClasses; ++r) {
        for (std::size_t c = 0; c < core::kNumClasses; ++c)
            counts[r][c] += other.counts[r][c];
    }
}

void accumulate_segmentation(std::span<const core::PointLabel> gt,
                             std::span<const core::PointLabel> pred,
                             std::span<const std::uint8_t> in_scope,
                             ConfusionMatrix& confusion) {
    if (gt.size() != pred.size() || (!in_scope.empty() && in_scope.size() != gt.size())) {
        throw std::invalid_argument("accumulate_segmentation: label counts differ");
    }
    for (std::size_t i = 0; i < gt.size(); ++i) {
        if (gt[i].class_id == 0 || (!in_scope.empty() && !in_scope[i])) continue;
        confusion.add(gt[i].class_id, pred[i].class_id);
    }
}

SegmentationMetrics segmentation_metrics(const ConfusionMatrix& confusion) {
    SegmentationMetrics metrics;
    double sum = 0.0;
    int present = 0;
    for (std::size_t c = 1; c < core::kNumClasses; ++c) {
        std::uint64_t row = 0;  // ground truth c
        std::uint64_t col = 0;  // predicted c (on labeled ground truth)
        for (std::size_t k = 0; k < core::kNumClasses; ++k) {
            row += confusion.counts[c][k];
            col += k == 0 ? 0 : confusion.counts[k][c];
        }
        const std::uint64_t tp = confusion.counts[c][c];
        const std::uint64_t uni = row + col - tp;
        metrics.num_points += row;
        if (uni == 0) continue;
        metrics.per_class[c] = {true, static_cast<double>(tp) / static_cast<double>(uni)};
        sum += metrics.per_class[c].iou;
        ++present;
    }
    metrics.miou = present > 0 ? sum / present : 0.0;
    return metrics;
}

}  // namespace zopp::eval
