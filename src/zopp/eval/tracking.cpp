// SPDX-License-Identifier: MIT
#include "zopp/eval/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "zopp/eval/iou.hpp"
#include "zopp/eval/overlap_graph.hpp"

namespace zopp::eval {
namespace {

// Track ids mapped to dense indices once, so the 101 passes index vectors instead of hashing.
struct DenseIds {
    std::vector<std::vector<std::uint32_t>> gt;    // [frame][box] -> dense object index
    std::vector<std::vector<std::uint32_t>> pred;  // [frame][box] -> dense track index
    std::size_t num_gt = 0;
    std::size_t num_pred = 0;
};

DenseIds dense_ids(const std::vector<FrameBoxes>& frames) {
    DenseIds ids;
    std::unordered_map<std::uint32_t, std::uint32_t> gt_index;
    std::unordered_map<std::uint32_t, std::uint32_t> pred_index;
    for (const FrameBoxes& frame : frames) {
        auto& gt = ids.gt.emplace_back();
        for (const EvalBox& b : frame.gt) {
            gt.push_back(
                gt_index.try_emplace(b.track_id, static_cast<std::uint32_t>(gt_index.size()))
                    .first->second);
        }
        auto& pred = ids.pred.emplace_back();
        for (const EvalBox& b : frame.pred) {
            pred.push_back(
                pred_index.try_emplace(b.track_id, static_cast<std::uint32_t>(pred_index.size()))
                    .first->second);
        }
    }
    ids.num_gt = gt_index.size();
    ids.num_pred = pred_index.size();
    return ids;
}

constexpr std::uint32_t kNone = UINT32_MAX;

// One CLEAR MOT pass over the sequence with the predictions scoring at least cutoff, following
// Waymo's MOT::Eval: M is a one-to-one object -> track mapping carried over frames.
ClearCounts clear_pass(const std::vector<FrameBoxes>& frames,
                       const std::vector<OverlapGraph>& graphs,
                       const DenseIds& ids,
                       const std::vector<std::vector<char>>& ignorable,
                       double cutoff) {
    ClearCounts counts;
    std::vector<std::uint32_t> gt_to_pred(ids.num_gt, kNone);  // M_{t-1}
    std::vector<std::uint32_t> pred_to_gt(ids.num_pred, kNone);
    std::vector<std::uint32_t> new_match(ids.num_gt, kNone);  // this frame, cleared after use
    std::vector<char> gt_here(ids.num_gt, 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> matched;  // (object, track) this frame
    std::vector<char> include_pred;
    std::vector<char> include_gt;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const FrameBoxes& frame = frames[f];
        // Predictions on don't-care ground truth only are not counted (they never match).
        std::size_t num_pred = 0;
        for (std::size_t p = 0; p < frame.pred.size(); ++p) {
            num_pred += frame.pred[p].score >= cutoff && !ignorable[f][p] ? 1U : 0U;
        }
        matched.clear();
        for (const OverlapComponent& component : graphs[f].components) {
            include_pred.assign(component.preds.size(), 0);
            for (std::size_t p = 0; p < component.preds.size(); ++p) {
                include_pred[p] = frame.pred[component.preds[p]].score >= cutoff ? 1 : 0;
            }
            include_gt.assign(component.gts.size(), 1);
            // A pair of M whose object and track are both here and still overlap enough is kept.
            for (std::size_t g = 0; g < component.gts.size(); ++g) {
                const std::uint32_t object = ids.gt[f][component.gts[g]];
                if (gt_to_pred[object] == kNone) continue;
                for (std::size_t p = 0; p < component.preds.size(); ++p) {
                    const double iou = component.iou[p * component.gts.size() + g];
                    if (include_pred[p] && iou > 0.0 &&
                        ids.pred[f][component.preds[p]] == gt_to_pred[object]) {
                        matched.emplace_back(object, gt_to_pred[object]);
                        counts.iou_sum += iou;
                        include_pred[p] = 0;
                        include_gt[g] = 0;
                        break;
                    }
                }
            }
            // The rest by Hungarian.
            for (const Match& m : match_component(component, include_pred, include_gt)) {
                matched.emplace_back(ids.gt[f][m.gt], ids.pred[f][m.pred]);
                counts.iou_sum += m.iou;
            }
        }
        counts.matches += matched.size();
        for (const std::uint32_t object : ids.gt[f])
            gt_here[object] = 1;
        for (const auto& [object, track] : matched)
            new_match[object] = track;
        // Mismatches (Waymo's ComputeNumMismatches): an object matched to another track than in
        // M; and a track taken from an object of M that is absent from this frame (eviction).
        for (const auto& [object, track] : matched) {
            if (gt_to_pred[object] != kNone && gt_to_pred[object] != track) ++counts.switches;
            const std::uint32_t owner = pred_to_gt[track];
            if (owner != kNone && !gt_here[owner] && new_match[owner] == kNone) ++counts.switches;
        }
        // Update M, keeping it one-to-one: an object whose track was taken is evicted.
        for (const auto& [object, track] : matched) {
            const std::uint32_t owner = pred_to_gt[track];
            if (owner != kNone && owner != object && new_match[owner] == kNone) {
                pred_to_gt[gt_to_pred[owner]] = kNone;
                gt_to_pred[owner] = kNone;
            }
        }
        for (const auto& [object, track] : matched) {
            if (gt_to_pred[object] != kNone && pred_to_gt[gt_to_pred[object]] == object) {
                pred_to_gt[gt_to_pred[object]] = kNone;
            }
        }
        for (const auto& [object, track] : matched) {
            gt_to_pred[object] = track;
            pred_to_gt[track] = object;
        }
        for (const std::uint32_t object : ids.gt[f])
            gt_here[object] = 0;
        for (const auto& [object, track] : matched)
            new_match[object] = kNone;
        counts.misses += frame.gt.size() - matched.size();
        counts.false_positives += num_pred - matched.size();
    }
    return counts;
}

struct HotaResult {
    double hota = 0.0, deta = 0.0, assa = 0.0;
};

HotaResult hota(const std::vector<FrameBoxes>& frames,
                const std::vector<std::vector<char>>& ignorable,
                double cutoff) {
    // Dense ids for the ground-truth objects and predicted tracks.
    std::map<std::uint32_t, std::size_t> gt_index;
    std::map<std::uint32_t, std::size_t> pred_index;
    std::vector<FrameBoxes> kept(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        kept[f].gt = frames[f].gt;
        for (std::size_t p = 0; p < frames[f].pred.size(); ++p) {
            // As TrackEval's preprocessing drops tracker boxes on distractor ground truth.
            if (frames[f].pred[p].score >= cutoff && !ignorable[f][p])
                kept[f].pred.push_back(frames[f].pred[p]);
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

ClearCounts clear_mot(const std::vector<FrameBoxes>& frames,
                      double iou_threshold,
                      double score_cutoff) {
    std::vector<OverlapGraph> graphs;
    graphs.reserve(frames.size());
    for (const FrameBoxes& frame : frames) {
        graphs.push_back(build_overlap_graph(frame, iou_threshold, iou_3d));
    }
    std::vector<std::vector<char>> ignorable;
    for (const FrameBoxes& frame : frames)
        ignorable.push_back(ignorable_predictions(frame, iou_threshold));
    return clear_pass(frames, graphs, dense_ids(frames), ignorable, score_cutoff);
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
    const DenseIds ids = dense_ids(frames);
    std::vector<std::vector<char>> ignorable;
    for (const FrameBoxes& frame : frames)
        ignorable.push_back(ignorable_predictions(frame, config.iou_threshold));
    // The passes are independent: run them in parallel, pick the best in cut-off order.
    std::vector<ClearCounts> passes(num_cutoffs);
    auto cutoff_at = [&](std::size_t i) {
        return num_cutoffs == 1 ? 0.0
                                : static_cast<double>(i) / static_cast<double>(num_cutoffs - 1);
    };
    tbb::parallel_for(std::size_t{0}, num_cutoffs, [&](std::size_t i) {
        passes[i] = clear_pass(frames, graphs, ids, ignorable, cutoff_at(i));
    });
    double best_mota = -std::numeric_limits<double>::infinity();
    ClearCounts best;
    for (std::size_t i = 0; i < num_cutoffs; ++i) {
        const ClearCounts& counts = passes[i];
        const double mota =
            1.0 - static_cast<double>(counts.misses + counts.switches + counts.false_positives) /
                      static_cast<double>(metrics.num_gt);
        if (mota > best_mota) {  // strictly better: ties stay at the lower cut-off
            best_mota = mota;
            best = counts;
            metrics.score_cutoff = cutoff_at(i);
        }
    }
    metrics.mota = best_mota;
    metrics.motp = best.matches > 0 ? best.iou_sum / static_cast<double>(best.matches) : 0.0;
    metrics.id_switches = best.switches;
    metrics.misses = best.misses;
    metrics.false_positives = best.false_positives;
    metrics.matches = best.matches;
    const HotaResult h = hota(frames, ignorable, metrics.score_cutoff);
    metrics.hota = h.hota;
    metrics.deta = h.deta;
    metrics.assa = h.assa;
    return metrics;
}

}  // namespace zopp::eval
