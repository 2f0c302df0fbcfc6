// SPDX-License-Identifier: MIT
// The pairs of one frame's predictions and ground truth that can match (IoU at or above the
// threshold), split into connected components. Matching is independent per component, and real
// frames have many tiny components (one object, one or two boxes), so matching them one by one
// is far cheaper than one Hungarian over the whole frame, with the same result.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "zopp/eval/detection.hpp"

namespace zopp::eval {

struct Match {
    std::uint32_t pred = 0;
    std::uint32_t gt = 0;
    double iou = 0.0;
};

struct OverlapComponent {
    std::vector<std::uint32_t> preds;  ///< by descending score, then index
    std::vector<std::uint32_t> gts;    ///< ascending
    std::vector<double> iou;           ///< preds.size() x gts.size(), 0 below the threshold
};

struct OverlapGraph {
    std::vector<OverlapComponent> components;  ///< only those with at least one edge
};

/// similarity(gt, pred) is evaluated for every pair; pairs >= threshold are edges.
[[nodiscard]] OverlapGraph build_overlap_graph(
    const FrameBoxes& frame,
    double threshold,
    const std::function<double(const core::Box3&, const core::Box3&)>& similarity);

/// Hungarian matching (maximum summed IoU) of a component restricted to the predictions with
/// include_pred[local index] set and the ground truth with include_gt[local index] set.
[[nodiscard]] std::vector<Match> match_component(const OverlapComponent& component,
                                                 const std::vector<char>& include_pred,
                                                 const std::vector<char>& include_gt);

}  // namespace zopp::eval
