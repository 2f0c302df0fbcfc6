// SPDX-License-Identifier: MIT
#include "zopp/eval/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "zopp/eval/iou.hpp"
#include "zopp/eval/overlap_graph.hpp"

namespace zopp::eval {
namespace {

// One CLEAR MOT pass over the sequence with the predictions scoring at least cutoff, following
// Waymo's MOT::Eval: M is a one-to-one object -> track mapping carried over frames.
ClearCounts clear_pass(const std::vector<FrameBoxes>& frames,
                       const std::vector<OverlapGraph>& graphs, double cutoff) {
    ClearCounts counts;
    std::unordered_map<std::uint32_t, std::uint32_t> gt_to_pred;  // M_{t-1}
    std::unordered_map<std::uint32_t, std::uint32_t> pred_to_gt;  // its inverse
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const FrameBoxes& frame = frames[f];
        std::size_t num_pred = 0;
        for (const EvalBox& pred : frame.pred) num_pred += pred.score >= cutoff ? 1U : 0U;
        std::unordered_map<std::uint32_t, std::uint32_t> new_matches;  // gt id -> pred id
        for (const OverlapComponent& component : graphs[f].components) {
            std::vector<char> include_pred(component.preds.size());
            for (std::size_t p = 0; p < component.preds.size(); ++p) {
                include_pred[p] = frame.pred[component.preds[p]].score >= cutoff ? 1 : 0;
            }
            std::vector<char> include_gt(component.gts.size(), 1);
            std::vector<Match> matches;
            // A pair of M whose object and track are both here and still overlap enough is kept.
            for (std::size_t g = 0; g < component.gts.size(); ++g) {
                const auto last = gt_to_pred.find(frame.gt[component.gts[g]].track_id);
                if (last == gt_to_pred.end()) continue;
                for (std::size_t p = 0; p < component.preds.size(); ++p) {
                    const double iou = component.iou[p * component.gts.size() + g];
                    if (include_pred[p] && iou > 0.0 &&
                        frame.pred[component.preds[p]].track_id == last->second) {
                        matches.push_back({component.preds[p], component.gts[g], iou});
                        include_pred[p] = 0;
                        include_gt[g] = 0;
                        break;
                    }
                }
            }
            // The rest by Hungarian.
            for (const Match& m : match_component(component, include_pred, include_gt)) {
                matches.push_back(m);
            }
            for (const Match& m : matches) {
                new_matches[frame.gt[m.gt].track_id] = frame.pred[m.pred].track_id;
                counts.iou_sum += m.iou;
            }
            counts.matches += matches.size();
        }
        std::unordered_map<std::uint32_t, char> gt_here;
        for (const EvalBox& gt : frame.gt) gt_here[gt.track_id] = 1;
        // Mismatches (Waymo's ComputeNumMismatches): an object matched to another track than in
        // M; and a track taken from an object of M that is absent from this frame (eviction).
        for (const auto& [gt_id, pred_id] : new_matches) {
            const auto previous = gt_to_pred.find(gt_id);
            if (previous != gt_to_pred.end() && previous->second != pred_id) ++counts.switches;
            const auto owner = pred_to_gt.find(pred_id);
            if (owner != pred_to_gt.end() && !gt_here.contains(owner->second) &&
                !new_matches.contains(owner->second)) {
                ++counts.switches;
            }
        }
        // Update M, keeping it one-to-one: an object whose track was taken is evicted.
        std::vector<std::uint32_t> evicted;
        for (const auto& [gt_id, pred_id] : new_matches) {
            gt_to_pred[gt_id] = pred_id;
            const auto owner = pred_to_gt.find(pred_id);
            if (owner != pred_to_gt.end() && !new_matches.contains(owner->second)) {
                evicted.push_back(owner->second);
            }
        }
        for (const std::uint32_t gt_id : evicted) gt_to_pred.erase(gt_id);
        pred_to_gt.clear();
        for (const auto& [gt_id, pred_id] : gt_to_pred) pred_to_gt[pred_id] = gt_id;
        counts.misses += frame.gt.size() - new_matches.size();
        counts.false_positives += num_pred - new_matches.size();
    }
    return counts;
}

struct HotaResult {
    double hota = 0.0, deta = 0.0, assa = 0.0;
};

HotaResult hota(const std::vector<FrameBoxes>& frames, double cutoff) {
    // Dense ids for the ground-truth objects and predicted tracks.
    std::map<std::uint32_t, std::size_t> gt_index;
    std::map<std::uint32_t, std::size_t> pred_index;
    std::vector<FrameBoxes> kept(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        kept[f].gt = frames[f].gt;
        for (const EvalBox& pred : frames[f].pred) {
            if (pred.score >= cutoff) kept[f].pred.push_back(pred);
        }
        for (const EvalBox& g : kept[f].gt)
            gt_index.emplace(g.track_id, gt_index.size());
        for (const EvalBox& p : kept[f].pred)
            pred_index.emplace(p.track_id, pred_index.size());
    }
    const std::size_t num_gt_ids = gt_index.size();
    const std::size_t num_pred_ids = pred_index.size();
    std::vector<double> gt_id_count(num_gt_ids, 0.0);
    std::vector<double> pred_id_count(num_pred_ids, 0.0);
    std::map<std::pair<std::size_t, std::size_t>, double> potential;  // sparse
    std::vector<OverlapGraph> graphs(frames.size());
    // Pass 1: the global alignment between every object and every track.
    for (std::size_t f = 0; f < kept.size(); ++f) {
        const FrameBoxes& frame = kept[f];
        graphs[f] = build_overlap_graph(frame, 0.0, iou_3d);
        std::vector<double> row_sum(frame.gt.size(), 0.0);    // per gt, over preds
        std::vector<double> col_sum(frame.pred.size(), 0.0);  // per pred, over gts
        for (const OverlapComponent& c : graphs[f].components) {
            for (std::size_t p = 0; p < c.preds.size(); ++p) {
                for (std::size_t g = 0; g < c.gts.size(); ++g) {
                    const double s = c.iou[p * c.gts.size() + g];
                    row_sum[c.gts[g]] += s;
                    col_sum[c.preds[p]] += s;
                }
            }
        }
        for (const OverlapComponent& c : graphs[f].components) {
            for (std::size_t p = 0; p < c.preds.size(); ++p) {
                for (std::size_t g = 0; g < c.gts.size(); ++g) {
                    const double s = c.iou[p * c.gts.size() + g];
                    const double denom = row_sum[c.gts[g]] + col_sum[c.preds[p]] - s;
                    if (s <= 0.0 || denom <= 1e-10) continue;
                    potential[{gt_index[frame.gt[c.gts[g]].track_id],
                               pred_index[frame.pred[c.preds[p]].track_id]}] += s / denom;
                }
            }
        }
        for (const EvalBox& g : frame.gt)
            gt_id_count[gt_index[g.track_id]] += 1.0;
        for (const EvalBox& p : frame.pred)
            pred_id_count[pred_index[p.track_id]] += 1.0;
    }
    auto alignment = [&](std::size_t gi, std::size_t pi) {
        const auto it = potential.find({gi, pi});
        if (it == potential.end()) return 0.0;
        return it->second / (gt_id_count[gi] + pred_id_count[pi] - it->second);
    };
    // Pass 2: per alpha, matches by Hungarian on alignment x similarity.
    constexpr int kAlphas = 19;
    std::array<double, kAlphas> tp{}, fn{}, fp{};
    std::array<std::map<std::pair<std::size_t, std::size_t>, double>, kAlphas> match_counts;
    for (std::size_t f = 0; f < kept.size(); ++f) {
        const FrameBoxes& frame = kept[f];
        std::vector<Match> matches;  // iou = similarity of the pair
        for (const OverlapComponent& c : graphs[f].components) {
            OverlapComponent scored = c;
            for (std::size_t p = 0; p < c.preds.size(); ++p) {
                for (std::size_t g = 0; g < c.gts.size(); ++g) {
                    scored.iou[p * c.gts.size() + g] *=
                        alignment(gt_index[frame.gt[c.gts[g]].track_id],
                                  pred_index[frame.pred[c.preds[p]].track_id]);
                }
            }
            for (Match m : match_component(scored, std::vector<char>(c.preds.size(), 1),
                                           std::vector<char>(c.gts.size(), 1))) {
                const auto p = static_cast<std::size_t>(
                    std::find(c.preds.begin(), c.preds.end(), m.pred) - c.preds.begin());
                const auto g = static_cast<std::size_t>(
                    std::lower_bound(c.gts.begin(), c.gts.end(), m.gt) - c.gts.begin());
                m.iou = c.iou[p * c.gts.size() + g];
                matches.push_back(m);
            }
        }
        for (int a = 0; a < kAlphas; ++a) {
            const double alpha = 0.05 * (a + 1);
            double matched = 0.0;
            for (const Match& m : matches) {
                if (m.iou < alpha - 1e-10) continue;
                matched += 1.0;
                match_counts[static_cast<std::size_t>(a)][{
                    gt_index[frame.gt[m.gt].track_id], pred_index[frame.pred[m.pred].track_id]}] +=
                    1.0;
            }
            tp[static_cast<std::size_t>(a)] += matched;
            fn[static_cast<std::size_t>(a)] += static_cast<double>(frame.gt.size()) - matched;
            fp[static_cast<std::size_t>(a)] += static_cast<double>(frame.pred.size()) - matched;
        }
    }
    HotaResult result;
    for (std::size_t a = 0; a < kAlphas; ++a) {
        double ass_sum = 0.0;
        for (const auto& [ids, count] : match_counts[a]) {
            ass_sum += count * count / (gt_id_count[ids.first] + pred_id_count[ids.second] - count);
        }
        const double assa = ass_sum / std::max(1.0, tp[a]);
        const double deta = tp[a] / std::max(1.0, tp[a] + fn[a] + fp[a]);
        result.assa += assa / kAlphas;
        result.deta += deta / kAlphas;
        result.hota += std::sqrt(deta * assa) / kAlphas;
    }
    return result;
}

}  // namespace

ClearCounts clear_mot(const std::vector<FrameBoxes>& frames, double iou_threshold,
                      double score_cutoff) {
    std::vector<OverlapGraph> graphs;
    graphs.reserve(frames.size());
    for (const FrameBoxes& frame : frames) {
        graphs.push_back(build_overlap_graph(frame, iou_threshold, iou_3d));
    }
    return clear_pass(frames, graphs, score_cutoff);
}

TrackingMetrics evaluate_tracking(const std::vector<FrameBoxes>& frames,
                                  const TrackingConfig& config) {
    std::vector<OverlapGraph> graphs;
    graphs.reserve(frames.size());
    TrackingMetrics metrics;
    for (const FrameBoxes& frame : frames) {
        graphs.push_back(build_overlap_graph(frame, config.iou_threshold, iou_3d));
        metrics.num_gt += frame.gt.size();
    }
    if (metrics.num_gt == 0) return metrics;
    const auto num_cutoffs = static_cast<std::size_t>(config.num_score_cutoffs);
    double best_mota = -std::numeric_limits<double>::infinity();
    ClearCounts best;
    for (std::size_t i = 0; i < num_cutoffs; ++i) {
        const double cutoff =
            num_cutoffs == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(num_cutoffs - 1);
        const ClearCounts counts = clear_pass(frames, graphs, cutoff);
        const double mota =
            1.0 - static_cast<double>(counts.misses + counts.switches + counts.false_positives) /
                      static_cast<double>(metrics.num_gt);
        if (mota > best_mota) {  // strictly better: ties stay at the lower cut-off
            best_mota = mota;
            best = counts;
            metrics.score_cutoff = cutoff;
        }
    }
    metrics.mota = best_mota;
    metrics.motp = best.matches > 0 ? best.iou_sum / static_cast<double>(best.matches) : 0.0;
    metrics.id_switches = best.switches;
    metrics.misses = best.misses;
    metrics.false_positives = best.false_positives;
    metrics.matches = best.matches;
    const HotaResult h = hota(frames, metrics.score_cutoff);
    metrics.hota = h.hota;
    metrics.deta = h.deta;
    metrics.assa = h.assa;
    return metrics;
}

}  // namespace zopp::eval
