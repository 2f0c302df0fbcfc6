// SPDX-License-Identifier: MIT
// Detection under a centre-distance criterion, as nuScenes defines it
// (nuscenes-devkit eval/detection/algo.py: accumulate, calc_ap): predictions of all frames by
// descending score, each taking the nearest unmatched ground truth of its frame in BEV, a match
// if the distance is strictly below the threshold. The paper reports this at 0.5, 1, 2, 4 m.
#pragma once

#include <vector>

#include "zopp/eval/detection.hpp"

namespace zopp::eval {

struct DistanceConfig {
    std::vector<double> thresholds_m{0.5, 1.0, 2.0, 4.0};
    double min_recall = 0.1;     ///< nuScenes detection_cvpr_2019
    double min_precision = 0.1;  ///< nuScenes detection_cvpr_2019
};

struct DistanceMetrics {
    std::vector<double> thresholds_m;
    std::vector<double> ap;      ///< nuScenes calc_ap, per threshold
    std::vector<double> recall;  ///< with every prediction, per threshold
    double mean_ap = 0.0;
    double mean_recall = 0.0;
    std::size_t num_gt = 0;
};

[[nodiscard]] DistanceMetrics evaluate_distance_detection(const std::vector<FrameBoxes>& frames,
                                                          const DistanceConfig& config);

}  // namespace zopp::eval
