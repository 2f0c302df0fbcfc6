// SPDX-License-Identifier: MIT
#include "zopp/eval/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "zopp/eval/hota.hpp"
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

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;  // (object, track)

// M of CLEAR MOT, one-to-one, and the scratch of one frame.
struct Mapping {
    std::vector<std::uint32_t> gt_to_pred;  // M_{t-1}
    std::vector<std::uint32_t> pred_to_gt;
    std::vector<std::uint32_t> new_match;  // this frame, cleared after use
    std::vector<char> gt_here;
    std::vector<char> include_pred;  // match_frame's scratch, reused over frames
    std::vector<char> include_gt;

    explicit Mapping(const DenseIds& ids)
        : gt_to_pred(ids.num_gt, kNone),
          pred_to_gt(ids.num_pred, kNone),
          new_match(ids.num_gt, kNone),
          gt_here(ids.num_gt, 0) {}
};

// Frame f's matches: the pairs of M still overlapping, then the rest by Hungarian.
void match_frame(const FrameBoxes& frame,
                 const OverlapGraph& graph,
                 const std::vector<std::uint32_t>& gt_ids,
                 const std::vector<std::uint32_t>& pred_ids,
                 double cutoff,
                 Mapping& m,
                 Pairs& matched,
                 ClearCounts& counts) {
    const std::vector<std::uint32_t>& gt_to_pred = m.gt_to_pred;
    std::vector<char>& include_pred = m.include_pred;
    std::vector<char>& include_gt = m.include_gt;
    matched.clear();
    for (const OverlapComponent& component : graph.components) {
        include_pred.assign(component.preds.size(), 0);
        for (std::size_t p = 0; p < component.preds.size(); ++p) {
            include_pred[p] = frame.pred[component.preds[p]].score >= cutoff ? 1 : 0;
        }
        include_gt.assign(component.gts.size(), 1);
        // A pair of M whose object and track are both here and still overlap enough is kept.
        for (std::size_t g = 0; g < component.gts.size(); ++g) {
            const std::uint32_t object = gt_ids[component.gts[g]];
            if (gt_to_pred[object] == kNone) continue;
            for (std::size_t p = 0; p < component.preds.size(); ++p) {
                const double iou = component.iou[p * component.gts.size() + g];
                if (include_pred[p] && iou > 0.0 &&
                    pred_ids[component.preds[p]] == gt_to_pred[object]) {
                    matched.emplace_back(object, gt_to_pred[object]);
                    counts.iou_sum += iou;
                    include_pred[p] = 0;
                    include_gt[g] = 0;
                    break;
                }
            }
        }
        // The rest by Hungarian.
        for (const Match& match : match_component(component, include_pred, include_gt)) {
            matched.emplace_back(gt_ids[match.gt], pred_ids[match.pred]);
            counts.iou_sum += match.iou;
        }
    }
}

// Counts the mismatches of frame f's matches and updates M.
void update_mapping(const std::vector<std::uint32_t>& gt_ids,
                    const Pairs& matched,
                    Mapping& m,
                    ClearCounts& counts) {
    std::vector<std::uint32_t>& gt_to_pred = m.gt_to_pred;
    std::vector<std::uint32_t>& pred_to_gt = m.pred_to_gt;
    std::vector<std::uint32_t>& new_match = m.new_match;
    std::vector<char>& gt_here = m.gt_here;
    for (const std::uint32_t object : gt_ids)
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
    for (const std::uint32_t object : gt_ids)
        gt_here[object] = 0;
    for (const auto& [object, track] : matched)
        new_match[object] = kNone;
}

// One CLEAR MOT pass over the sequence with the predictions scoring at least cutoff, following
// Waymo's MOT::Eval: M is a one-to-one object -> track mapping carried over frames.
ClearCounts clear_pass(const std::vector<FrameBoxes>& frames,
                       const std::vector<OverlapGraph>& graphs,
                       const DenseIds& ids,
                       const std::vector<std::vector<char>>& ignorable,
                       double cutoff) {
    ClearCounts counts;
    Mapping mapping(ids);
    Pairs matched;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const FrameBoxes& frame = frames[f];
        // Predictions on don't-care ground truth only are not counted (they never match).
        std::size_t num_pred = 0;
        for (std::size_t p = 0; p < frame.pred.size(); ++p) {
            num_pred += frame.pred[p].score >= cutoff && !ignorable[f][p] ? 1U : 0U;
        }
        match_frame(frame, graphs[f], ids.gt[f], ids.pred[f], cutoff, mapping, matched, counts);
        counts.matches += matched.size();
        update_mapping(ids.gt[f], matched, mapping, counts);
        counts.misses += frame.gt.size() - matched.size();
        counts.false_positives += num_pred - matched.size();
    }
    return counts;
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
    const detail::HotaResult h = detail::hota(frames, ignorable, metrics.score_cutoff);
    metrics.hota = h.hota;
    metrics.deta = h.deta;
    metrics.assa = h.assa;
    return metrics;
}

}  // namespace zopp::eval
