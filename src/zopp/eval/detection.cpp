// SPDX-License-Identifier: MIT
#include "zopp/eval/detection.hpp"

#include "zopp/eval/average_precision.hpp"
#include "zopp/eval/iou.hpp"
#include "zopp/eval/overlap_graph.hpp"

namespace zopp::eval {
namespace {

// Counts at one score cut-off.
struct Counts {
    double tp = 0.0;
    double fp = 0.0;
    double heading_sum = 0.0;  // sum of heading accuracies of the true positives
    double matched_l1 = 0.0;   // true positives whose ground truth is L1
    double num_gt_l1 = 0.0;
    double num_gt_l2 = 0.0;
};

LevelMetrics finish(const std::vector<Counts>& by_cutoff, int level, double recall_delta) {
    std::vector<double> precisions;
    std::vector<double> heading_precisions;
    std::vector<double> recalls;
    for (const Counts& c : by_cutoff) {
        // L1 counts every matched prediction as a true positive but only L1 misses as misses.
        const double fn = level == 0 ? c.num_gt_l1 - c.matched_l1 : c.num_gt_l2 - c.tp;
        const double recall = c.tp + fn > 0.0 ? c.tp / (c.tp + fn) : 0.0;
        double precision = c.tp + c.fp > 0.0 ? c.tp / (c.tp + c.fp) : 0.0;
        double heading_precision = c.tp + c.fp > 0.0 ? c.heading_sum / (c.tp + c.fp) : 0.0;
        if (recall == 0.0) precision = heading_precision = 1.0;  // Waymo's convention
        precisions.push_back(precision);
        heading_precisions.push_back(heading_precision);
        recalls.push_back(recall);
    }
    LevelMetrics metrics;
    metrics.num_gt = static_cast<std::size_t>(level == 0 ? by_cutoff.front().num_gt_l1
                                                         : by_cutoff.front().num_gt_l2);
    if (metrics.num_gt == 0) return metrics;
    metrics.ap = waymo_average_precision(precisions, recalls, recall_delta);
    metrics.aph = waymo_average_precision(heading_precisions, recalls, recall_delta);
    metrics.recall = recalls.front();
    metrics.curve_precision = std::move(precisions);
    metrics.curve_recall = std::move(recalls);
    return metrics;
}

std::array<LevelMetrics, 2> evaluate_levels(const std::vector<FrameBoxes>& frames,
                                            const DetectionConfig& config) {
    const auto num_cutoffs = static_cast<std::size_t>(config.num_score_cutoffs);
    std::vector<Counts> counts(num_cutoffs);
    auto cutoff = [&](std::size_t i) {
        return num_cutoffs == 1 ? 0.0
                                : static_cast<double>(i) / static_cast<double>(num_cutoffs - 1);
    };
    for (const FrameBoxes& frame : frames) {
        for (const EvalBox& gt : frame.gt) {
            for (Counts& c : counts) {
                c.num_gt_l2 += 1.0;
                if (gt.difficulty <= 1) c.num_gt_l1 += 1.0;
            }
        }
        // Every prediction at or above a cut-off is a false positive unless matched there (or on
        // don't-care ground truth only, which never matches).
        const std::vector<char> ignorable = ignorable_predictions(frame, config.iou_threshold);
        for (std::size_t p = 0; p < frame.pred.size(); ++p) {
            if (ignorable[p]) continue;
            for (std::size_t i = 0; i < num_cutoffs && frame.pred[p].score >= cutoff(i); ++i) {
                counts[i].fp += 1.0;
            }
        }
        // Within a component the predictions at a cut-off are its k best by score: match each
        // distinct k once and credit every cut-off that selects it.
        const OverlapGraph graph = build_overlap_graph(frame, config.iou_threshold, iou_3d);
        for (const OverlapComponent& component : graph.components) {
            const std::vector<char> all_gt(component.gts.size(), 1);
            std::vector<char> include(component.preds.size(), 0);
            for (std::size_t k = 1; k <= component.preds.size(); ++k) {
                include[k - 1] = 1;
                const double score_k = frame.pred[component.preds[k - 1]].score;
                const double score_next =
                    k < component.preds.size() ? frame.pred[component.preds[k]].score : -1.0;
                if (score_next == score_k) continue;  // ties enter together
                // The cut-offs c with score_next < c <= score_k select exactly these k.
                std::size_t first = 0;
                while (first < num_cutoffs && !(cutoff(first) > score_next))
                    ++first;
                std::size_t last = first;
                while (last < num_cutoffs && cutoff(last) <= score_k)
                    ++last;
                if (first == last) continue;
                const std::vector<Match> matches = match_component(component, include, all_gt);
                for (std::size_t i = first; i < last; ++i) {
                    for (const Match& m : matches) {
                        const EvalBox& gt = frame.gt[m.gt];
                        counts[i].fp -= 1.0;
                        counts[i].tp += 1.0;
                        counts[i].heading_sum += heading_accuracy(
                            frame.pred[m.pred].box.heading_rad, gt.box.heading_rad);
                        if (gt.difficulty <= 1) counts[i].matched_l1 += 1.0;
                    }
                }
            }
        }
    }
    return {finish(counts, 0, config.recall_delta), finish(counts, 1, config.recall_delta)};
}

}  // namespace

std::vector<char> ignorable_predictions(const FrameBoxes& frame, double threshold) {
    std::vector<char> ignorable(frame.pred.size(), 0);
    if (frame.ignore.empty()) return ignorable;
    for (std::size_t p = 0; p < frame.pred.size(); ++p) {
        bool on_ignore = false;
        for (const EvalBox& g : frame.ignore)
            on_ignore = on_ignore || iou_3d(g.box, frame.pred[p].box) >= threshold;
        if (!on_ignore) continue;
        bool on_real = false;
        for (const EvalBox& g : frame.gt)
            on_real = on_real || iou_3d(g.box, frame.pred[p].box) >= threshold;
        ignorable[p] = on_real ? 0 : 1;
    }
    return ignorable;
}

std::size_t range_shard(const Eigen::Vector3d& center) {
    const double range_m = center.norm();  // Waymo: 3D distance, not BEV
    return range_m < kRangeShardStarts_m[1] ? 0 : range_m < kRangeShardStarts_m[2] ? 1 : 2;
}

DetectionMetrics evaluate_detection(const std::vector<FrameBoxes>& frames,
                                    const DetectionConfig& config) {
    DetectionMetrics metrics;
    metrics.level = evaluate_levels(frames, config);
    // Waymo's RANGE breakdown is not ground-truth-only (breakdown_generator.h): predictions
    // and ground truth are each sharded by their own range and matched within the shard.
    for (std::size_t shard = 0; shard < 3; ++shard) {
        std::vector<FrameBoxes> in_shard(frames.size());
        for (std::size_t f = 0; f < frames.size(); ++f) {
            for (const EvalBox& b : frames[f].gt) {
                if (range_shard(b.box.center) == shard) in_shard[f].gt.push_back(b);
            }
            for (const EvalBox& b : frames[f].pred) {
                if (range_shard(b.box.center) == shard) in_shard[f].pred.push_back(b);
            }
            for (const EvalBox& b : frames[f].ignore) {
                if (range_shard(b.box.center) == shard) in_shard[f].ignore.push_back(b);
            }
        }
        metrics.range[shard] = evaluate_levels(in_shard, config);
    }
    return metrics;
}

}  // namespace zopp::eval
