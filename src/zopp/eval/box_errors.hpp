// SPDX-License-Identifier: MIT
// Per-box errors of the detections that found their object, as nuScenes' true-positive errors
// (nuscenes-devkit eval/detection/algo.py, accumulate: ATE, ASE, AOE): predictions greedy by
// descending score, each taking the nearest unmatched ground truth of its frame in BEV within
// the match distance (2 m, nuScenes' TP threshold). The report draws their histograms.
#pragma once

#include <vector>

#include "zopp/eval/detection.hpp"

namespace zopp::eval {

struct BoxError {
    double center_m = 0.0;  ///< BEV centre distance
    double length_m = 0.0;  ///< prediction minus ground truth, signed
    double width_m = 0.0;
    double height_m = 0.0;
    double yaw_rad = 0.0;  ///< |heading difference| wrapped to [0, pi]
};

struct BoxErrorConfig {
    double match_distance_m = 2.0;  ///< nuScenes dist_th_tp
};

/// One error per matched prediction, frame by frame, in match order. Don't-care ground truth
/// (FrameBoxes::ignore) is not matched.
[[nodiscard]] std::vector<BoxError> matched_box_errors(const std::vector<FrameBoxes>& frames,
                                                       const BoxErrorConfig& config);

/// Counts of values in bins [start + i * width, start + (i + 1) * width), plus those below and
/// at or above the range.
struct Histogram {
    double start = 0.0;
    double width = 1.0;
    std::vector<std::size_t> counts;
    std::size_t below = 0;
    std::size_t above = 0;
};

[[nodiscard]] Histogram histogram(const std::vector<double>& values,
                                  double start,
                                  double width,
                                  std::size_t bins);

/// The median (mean of the two middle values for an even count); 0 for no values.
[[nodiscard]] double median(std::vector<double> values);

}  // namespace zopp::eval
