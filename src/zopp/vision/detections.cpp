// SPDX-License-Identifier: MIT
#include "zopp/vision/detections.hpp"

#include <algorithm>
#include <numeric>

namespace zopp::vision {

float box_iou(const BoxF& a, const BoxF& b) {
    const BoxF inter{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
                     std::min(a.y1, b.y1)};
    const float i = inter.area();
    const float u = a.area() + b.area() - i;
    return u > 0 ? i / u : 0.0F;
}

BoxF scaled(const BoxF& box, double factor) {
    const auto f = static_cast<float>(factor);
    return {box.x0 * f, box.y0 * f, box.x1 * f, box.y1 * f};
}

std::vector<Detection2D> select_detections(std::span<const float> boxes_xyxy,
                                           std::span<const float> scores,
                                           std::span<const float> label_scores,
                                           std::span<const std::int64_t> labels,
                                           double scale,
                                           int width_px,
                                           int height_px,
                                           const DetectionConfig& config) {
    const auto w = static_cast<float>(width_px);
    const auto h = static_cast<float>(height_px);
    std::vector<Detection2D> candidates;
    for (std::size_t i = 0; i < scores.size(); ++i) {
        if (labels[i] < 0 || scores[i] < config.box_threshold ||
            label_scores[i] < config.text_threshold)
            continue;
        const BoxF raw{boxes_xyxy[4 * i], boxes_xyxy[4 * i + 1], boxes_xyxy[4 * i + 2],
                       boxes_xyxy[4 * i + 3]};
        BoxF box = scaled(raw, 1.0 / scale);
        box = {std::clamp(box.x0, 0.0F, w), std::clamp(box.y0, 0.0F, h),
               std::clamp(box.x1, 0.0F, w), std::clamp(box.y1, 0.0F, h)};
        if (box.area() <= 0 || box.area() > config.max_box_fraction * w * h) continue;
        candidates.push_back({box, scores[i], static_cast<int>(labels[i])});
    }
    // Strongest first; ties by position so the order never depends on the module's.
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Detection2D& a, const Detection2D& b) {
                         if (a.score != b.score) return a.score > b.score;
                         if (a.box.x0 != b.box.x0) return a.box.x0 < b.box.x0;
                         return a.box.y0 < b.box.y0;
                     });
    std::vector<Detection2D> kept;
    for (const Detection2D& d : candidates) {
        const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](const Detection2D& k) {
            return k.prompt == d.prompt && box_iou(k.box, d.box) > config.nms_iou;
        });
        if (!suppressed) kept.push_back(d);
        if (static_cast<int>(kept.size()) >= config.max_detections) break;
    }
    return kept;
}

}  // namespace zopp::vision
