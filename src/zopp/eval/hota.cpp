// SPDX-License-Identifier: MIT
#include "zopp/eval/hota.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "zopp/eval/iou.hpp"
#include "zopp/eval/overlap_graph.hpp"

namespace zopp::eval::detail {
namespace {

using IdPair = std::pair<std::size_t, std::size_t>;  // (dense object, dense track)

// The kept boxes and dense ids for the ground-truth objects and predicted tracks.
struct Kept {
    std::vector<FrameBoxes> frames;
    std::map<std::uint32_t, std::size_t> gt_index;
    std::map<std::uint32_t, std::size_t> pred_index;
};

Kept keep_boxes(const std::vector<FrameBoxes>& frames,
                const std::vector<std::vector<char>>& ignorable,
                double cutoff) {
    Kept k;
    std::vector<FrameBoxes>& kept = k.frames;
    std::map<std::uint32_t, std::size_t>& gt_index = k.gt_index;
    std::map<std::uint32_t, std::size_t>& pred_index = k.pred_index;
    kept.resize(frames.size());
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
    return k;
}

// Pass 1: the global alignment between every object and every track (and the overlap graphs
// that pass 2 reuses).
struct Alignment {
    std::vector<double> gt_id_count;
    std::vector<double> pred_id_count;
    std::map<IdPair, double> potential;  // sparse
    std::vector<OverlapGraph> graphs;

    [[nodiscard]] double operator()(std::size_t gi, std::size_t pi) const {
        const auto it = potential.find({gi, pi});
        if (it == potential.end()) return 0.0;
        return it->second / (gt_id_count[gi] + pred_id_count[pi] - it->second);
    }
};

// One frame's share of the alignment potential: each pair's IoU over the union of the pair's
// row and column sums.
void add_potential(const FrameBoxes& frame, Kept& k, const OverlapGraph& graph, Alignment& a) {
    std::map<std::uint32_t, std::size_t>& gt_index = k.gt_index;
    std::map<std::uint32_t, std::size_t>& pred_index = k.pred_index;
    std::vector<double> row_sum(frame.gt.size(), 0.0);    // per gt, over preds
    std::vector<double> col_sum(frame.pred.size(), 0.0);  // per pred, over gts
    for (const OverlapComponent& c : graph.components) {
        for (std::size_t p = 0; p < c.preds.size(); ++p) {
            for (std::size_t g = 0; g < c.gts.size(); ++g) {
                const double s = c.iou[p * c.gts.size() + g];
                row_sum[c.gts[g]] += s;
                col_sum[c.preds[p]] += s;
            }
        }
    }
    for (const OverlapComponent& c : graph.components) {
        for (std::size_t p = 0; p < c.preds.size(); ++p) {
            for (std::size_t g = 0; g < c.gts.size(); ++g) {
                const double s = c.iou[p * c.gts.size() + g];
                const double denom = row_sum[c.gts[g]] + col_sum[c.preds[p]] - s;
                if (s <= 0.0 || denom <= 1e-10) continue;
                a.potential[{gt_index[frame.gt[c.gts[g]].track_id],
                             pred_index[frame.pred[c.preds[p]].track_id]}] += s / denom;
            }
        }
    }
}

Alignment global_alignment(Kept& k) {
    Alignment a;
    a.gt_id_count.assign(k.gt_index.size(), 0.0);
    a.pred_id_count.assign(k.pred_index.size(), 0.0);
    a.graphs.resize(k.frames.size());
    for (std::size_t f = 0; f < k.frames.size(); ++f) {
        const FrameBoxes& frame = k.frames[f];
        a.graphs[f] = build_overlap_graph(frame, 0.0, iou_3d);
        add_potential(frame, k, a.graphs[f], a);
        for (const EvalBox& g : frame.gt)
            a.gt_id_count[k.gt_index[g.track_id]] += 1.0;
        for (const EvalBox& p : frame.pred)
            a.pred_id_count[k.pred_index[p.track_id]] += 1.0;
    }
    return a;
}

// Pass 2 for one frame: matches by Hungarian on alignment x similarity; each match's iou is the
// pair's similarity.
std::vector<Match> aligned_matches(const FrameBoxes& frame,
                                   const OverlapGraph& graph,
                                   Kept& k,
                                   const Alignment& alignment) {
    std::map<std::uint32_t, std::size_t>& gt_index = k.gt_index;
    std::map<std::uint32_t, std::size_t>& pred_index = k.pred_index;
    std::vector<Match> matches;
    for (const OverlapComponent& c : graph.components) {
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
    return matches;
}

constexpr int kAlphas = 19;

struct AlphaCounts {
    std::array<double, kAlphas> tp{}, fn{}, fp{};
    std::array<std::map<IdPair, double>, kAlphas> match_counts;
};

// A frame's matches counted at every alpha.
void count_alphas(const FrameBoxes& frame,
                  const std::vector<Match>& matches,
                  Kept& k,
                  AlphaCounts& counts) {
    std::map<std::uint32_t, std::size_t>& gt_index = k.gt_index;
    std::map<std::uint32_t, std::size_t>& pred_index = k.pred_index;
    auto& [tp, fn, fp, match_counts] = counts;
    for (int a = 0; a < kAlphas; ++a) {
        const double alpha = 0.05 * (a + 1);
        double matched = 0.0;
        for (const Match& m : matches) {
            if (m.iou < alpha - 1e-10) continue;
            matched += 1.0;
            match_counts[static_cast<std::size_t>(a)][{
                gt_index[frame.gt[m.gt].track_id], pred_index[frame.pred[m.pred].track_id]}] += 1.0;
        }
        tp[static_cast<std::size_t>(a)] += matched;
        fn[static_cast<std::size_t>(a)] += static_cast<double>(frame.gt.size()) - matched;
        fp[static_cast<std::size_t>(a)] += static_cast<double>(frame.pred.size()) - matched;
    }
}

HotaResult scores(const AlphaCounts& counts, const Alignment& alignment) {
    const auto& [tp, fn, fp, match_counts] = counts;
    const std::vector<double>& gt_id_count = alignment.gt_id_count;
    const std::vector<double>& pred_id_count = alignment.pred_id_count;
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

HotaResult hota(const std::vector<FrameBoxes>& frames,
                const std::vector<std::vector<char>>& ignorable,
                double cutoff) {
    Kept kept = keep_boxes(frames, ignorable, cutoff);
    const Alignment alignment = global_alignment(kept);
    AlphaCounts counts;
    for (std::size_t f = 0; f < kept.frames.size(); ++f) {
        const FrameBoxes& frame = kept.frames[f];
        count_alphas(frame, aligned_matches(frame, alignment.graphs[f], kept, alignment), kept,
                     counts);
    }
    return scores(counts, alignment);
}

}  // namespace zopp::eval::detail
