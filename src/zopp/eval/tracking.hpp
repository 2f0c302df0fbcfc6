// SPDX-License-Identifier: MIT
// Multi-object tracking metrics of one detection group on 3D boxes.
// - CLEAR MOT as Waymo computes it (metrics/mot.cc, tracking_metrics.cc): per frame a ground
//   truth keeps its previous match if they still overlap at the threshold, the rest is matched
//   by Hungarian on 3D IoU; an id switch is a ground truth matched to another track id than the
//   last time; MOTA = 1 - (misses + switches + false positives) / ground truth, reported at the
//   score cut-off (of 101) with the best MOTA, ties to the lower cut-off.
// - MOTP as TrackEval's CLEAR defines it: the mean IoU of the matches (1 is perfect). Waymo's
//   MOTP is 1 minus this.
// - HOTA (Luiten et al. 2021; TrackEval trackeval/metrics/hota.py) with 3D IoU as the
//   similarity, on the predictions above the MOTA cut-off, averaged over alpha = 0.05..0.95.
#pragma once

#include <cstddef>
#include <vector>

#include "zopp/eval/detection.hpp"

namespace zopp::eval {

struct TrackingConfig {
    double iou_threshold = 0.7;  ///< the group's detection threshold
    int num_score_cutoffs = 101;
};

struct TrackingMetrics {
    double mota = 0.0;
    double motp = 0.0;  ///< mean IoU of matches
    double hota = 0.0;
    double deta = 0.0;
    double assa = 0.0;
    std::size_t id_switches = 0;
    std::size_t misses = 0;
    std::size_t false_positives = 0;
    std::size_t matches = 0;
    std::size_t num_gt = 0;
    double score_cutoff = 0.0;  ///< where MOTA is best
};

/// CLEAR MOT counts of one pass at one score cut-off.
struct ClearCounts {
    std::size_t misses = 0;
    std::size_t false_positives = 0;
    std::size_t switches = 0;
    std::size_t matches = 0;
    double iou_sum = 0.0;
};

/// The CLEAR MOT pass at one score cut-off (what evaluate_tracking does at each of its cut-offs).
[[nodiscard]] ClearCounts clear_mot(const std::vector<FrameBoxes>& frames,
                                    double iou_threshold,
                                    double score_cutoff);

/// frames in time order; EvalBox::track_id identifies ground-truth objects and predicted tracks.
[[nodiscard]] TrackingMetrics evaluate_tracking(const std::vector<FrameBoxes>& frames,
                                                const TrackingConfig& config);

}  // namespace zopp::eval
