// SPDX-License-Identifier: MIT
// Motion-state accuracy of tracks (zopp's metric for paper 3.3's static/dynamic split): the share
// of matched ground-truth tracks whose matched predicted track has the same motion state.
// Matching: per frame, a maximum-weight assignment of predictions to ground truth on BEV centre
// distance below max_distance_m (weight max_distance_m - distance); each ground-truth track takes
// the predicted track it was assigned to in the most frames (ties: the lower id).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/eval/detection.hpp"

namespace zopp::eval {

struct MotionAccuracy {
    double accuracy = 0.0;  ///< correct / matched_tracks (0 when nothing matched)
    std::size_t matched_tracks = 0;
    std::size_t correct = 0;
};

[[nodiscard]] MotionAccuracy evaluate_motion_accuracy(
    const std::vector<FrameBoxes>& frames,
    const std::map<std::uint32_t, core::MotionState>& gt_motion,
    const std::map<std::uint32_t, core::MotionState>& pred_motion,
    double max_distance_m = 2.0);

}  // namespace zopp::eval
