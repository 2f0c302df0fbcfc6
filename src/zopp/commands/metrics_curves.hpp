// SPDX-License-Identifier: MIT
// The parts of zopp-metrics/1 that the report draws rather than prints (docs/metrics.md):
// each detection group's precision/recall curves and the histograms of its box errors.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/eval/detection.hpp"

namespace zopp::commands {

/// det.GROUP.pr: {"cutoffs": [0, 0.01, ...], "l1": {"precision": [...], "recall": [...]}, "l2":
/// ...}, one point per score cut-off (rounded to 1e-4); a level without ground truth is null.
[[nodiscard]] nlohmann::json pr_curves_json(const eval::DetectionMetrics& metrics,
                                            const eval::DetectionConfig& config);

/// det.GROUP.errors: the nuScenes-style true-positive errors (eval/box_errors.hpp) as counts,
/// mean, median and histogram per quantity: center_m, length_m, width_m, height_m, yaw_deg.
[[nodiscard]] nlohmann::json box_errors_json(const std::vector<eval::FrameBoxes>& frames);

}  // namespace zopp::commands
