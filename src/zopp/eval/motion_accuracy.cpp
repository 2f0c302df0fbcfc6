// SPDX-License-Identifier: MIT
#include "zopp/eval/motion_accuracy.hpp"

#include "zopp/eval/hungarian.hpp"

namespace zopp::eval {

MotionAccuracy evaluate_motion_accuracy(
    const std::vector<FrameBoxes>& frames,
    const std::map<std::uint32_t, core::MotionState>& gt_motion,
    const std::map<std::uint32_t, core::MotionState>& pred_motion,
    double max_distance_m) {
    std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> votes;  // gt -> pred -> frames
    std::vector<double> weights;
    for (const FrameBoxes& f : frames) {
        if (f.gt.empty() || f.pred.empty()) continue;
        weights.assign(f.gt.size() * f.pred.size(), 0.0);
        for (std::size_t g = 0; g < f.gt.size(); ++g) {
            for (std::size_t p = 0; p < f.pred.size(); ++p) {
                const double d =
                    (f.gt[g].box.center.head<2>() - f.pred[p].box.center.head<2>()).norm();
                if (d < max_distance_m) weights[g * f.pred.size() + p] = max_distance_m - d;
            }
        }
        for (const auto& [g, p] : max_weight_assignment(weights, f.gt.size(), f.pred.size()))
            ++votes[f.gt[g].track_id][f.pred[p].track_id];
    }
    MotionAccuracy out;
    for (const auto& [gt_id, preds] : votes) {
        std::uint32_t best = 0;
        std::size_t best_votes = 0;
        for (const auto& [pred_id, n] : preds) {  // ascending ids: ties keep the lower
            if (n > best_votes) {
                best_votes = n;
                best = pred_id;
            }
        }
        const auto g = gt_motion.find(gt_id);
        const auto p = pred_motion.find(best);
        if (g == gt_motion.end() || p == pred_motion.end()) continue;
        ++out.matched_tracks;
        if (g->second == p->second) ++out.correct;
    }
    if (out.matched_tracks > 0)
        out.accuracy = static_cast<double>(out.correct) / static_cast<double>(out.matched_tracks);
    return out;
}

}  // namespace zopp::eval
