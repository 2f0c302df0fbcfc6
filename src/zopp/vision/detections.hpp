// SPDX-License-Identifier: MIT
// From a detector's raw output to the boxes SAM-Track keeps (paper 3.1.1: Grounding DINO with
// text prompts): box and text thresholds, SAM-Track's drop of boxes covering most of the image,
// per-prompt non-maximum suppression, then the strongest first.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace zopp::vision {

/// An axis-aligned box, xyxy, in pixel-edge coordinates of some frame (camera, model input or
/// mask grid: the caller says which).
struct BoxF {
    float x0 = 0;
    float y0 = 0;
    float x1 = 0;
    float y1 = 0;
    [[nodiscard]] float area() const { return x1 > x0 && y1 > y0 ? (x1 - x0) * (y1 - y0) : 0.0F; }
};

[[nodiscard]] float box_iou(const BoxF& a, const BoxF& b);
[[nodiscard]] BoxF scaled(const BoxF& box, double factor);

struct Detection2D {
    BoxF box;
    float score = 0;
    int prompt = -1;  ///< index into the detector's prompt list
};

/// SAM-Track's defaults (its app's sliders: box 0.25, text 0.25, box size 0.5; NMS 0.8 as
/// Grounded-SAM's demo).
struct DetectionConfig {
    double box_threshold = 0.25;    ///< a box is kept if its score reaches it
    double text_threshold = 0.25;   ///< ... and its prompt's own score reaches this
    double max_box_fraction = 0.5;  ///< drop boxes larger than this fraction of the image
    double nms_iou = 0.8;      ///< per prompt, a box overlapping a stronger one more is dropped
    int max_detections = 100;  ///< per image, strongest first
};

/// Raw detections of one image in input pixels -> kept detections in camera pixels (divided
/// by scale, clipped to the image). boxes: N x 4; scores, label_scores, labels: N.
[[nodiscard]] std::vector<Detection2D> select_detections(std::span<const float> boxes_xyxy,
                                                         std::span<const float> scores,
                                                         std::span<const float> label_scores,
                                                         std::span<const std::int64_t> labels,
                                                         double scale,
                                                         int width_px,
                                                         int height_px,
                                                         const DetectionConfig& config);

}  // namespace zopp::vision
