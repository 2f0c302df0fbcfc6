// SPDX-License-Identifier: MIT
#include "zopp/eval/distance_detection.hpp"

#include <algorithm>
#include <limits>

#include "zopp/eval/average_precision.hpp"

namespace zopp::eval {

DistanceMetrics evaluate_distance_detection(const std::vector<FrameBoxes>& frames,
                                            const DistanceConfig& config) {
    struct Ref {
        std::size_t frame, index;
        double score;
    };
    std::vector<Ref> preds;
    std::size_t num_gt = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        num_gt += frames[f].gt.size();
        for (std::size_t i = 0; i < frames[f].pred.size(); ++i) {
            preds.push_back({f, i, frames[f].pred[i].score});
        }
    }
    // nuScenes sorts by descending score (argsort of -score); ties keep frame order here.
    std::stable_sort(preds.begin(), preds.end(),
                     [](const Ref& a, const Ref& b) { return a.score > b.score; });

    DistanceMetrics metrics;
    metrics.thresholds_m = config.thresholds_m;
    metrics.num_gt = num_gt;
    for (const double threshold_m : config.thresholds_m) {
        std::vector<std::vector<char>> taken(frames.size());
        for (std::size_t f = 0; f < frames.size(); ++f)
            taken[f].assign(frames[f].gt.size(), 0);
        std::vector<double> precision;
        std::vector<double> recall;
        double tp = 0.0;
        double fp = 0.0;
        for (const Ref& ref : preds) {
            const FrameBoxes& frame = frames[ref.frame];
            const Eigen::Vector2d center = frame.pred[ref.index].box.center.head<2>();
            double best_m = std::numeric_limits<double>::infinity();
            std::size_t best = frame.gt.size();
            for (std::size_t g = 0; g < frame.gt.size(); ++g) {
                if (taken[ref.frame][g]) continue;
                const double d = (frame.gt[g].box.center.head<2>() - center).norm();
                if (d < best_m) {
                    best_m = d;
                    best = g;
                }
            }
            if (best < frame.gt.size() && best_m < threshold_m) {
                taken[ref.frame][best] = 1;
                tp += 1.0;
            } else {
                bool on_ignore = false;
                for (const EvalBox& g : frame.ignore) {
                    on_ignore = on_ignore || (g.box.center.head<2>() - center).norm() < threshold_m;
                }
                if (on_ignore) continue;  // don't-care: neither TP nor FP
                fp += 1.0;
            }
            precision.push_back(tp / (tp + fp));
            recall.push_back(num_gt > 0 ? tp / static_cast<double>(num_gt) : 0.0);
        }
        const double ap = num_gt == 0
                              ? 0.0
                              : nuscenes_average_precision(precision, recall, config.min_recall,
                                                           config.min_precision);
        metrics.ap.push_back(ap);
        metrics.recall.push_back(recall.empty() ? 0.0 : recall.back());
    }
    const auto n = static_cast<double>(config.thresholds_m.size());
    for (std::size_t i = 0; i < config.thresholds_m.size(); ++i) {
        metrics.mean_ap += metrics.ap[i] / n;
        metrics.mean_recall += metrics.recall[i] / n;
    }
    return metrics;
}

}  // namespace zopp::eval
