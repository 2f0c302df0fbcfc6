// SPDX-License-Identifier: MIT
#include "zopp/eval/overlap_graph.hpp"

#include <algorithm>
#include <numeric>

#include "zopp/core/union_find.hpp"
#include "zopp/eval/hungarian.hpp"

namespace zopp::eval {
OverlapGraph build_overlap_graph(
    const FrameBoxes& frame,
    double threshold,
    const std::function<double(const core::Box3&, const core::Box3&)>& similarity) {
    const auto num_pred = static_cast<std::uint32_t>(frame.pred.size());
    const auto num_gt = static_cast<std::uint32_t>(frame.gt.size());
    struct Edge {
        std::uint32_t pred, gt;
        double iou;
    };
    std::vector<Edge> edges;
    for (std::uint32_t p = 0; p < num_pred; ++p) {
        for (std::uint32_t g = 0; g < num_gt; ++g) {
            const double iou = similarity(frame.gt[g].box, frame.pred[p].box);
            if (iou >= threshold && iou > 0.0) edges.push_back({p, g, iou});
        }
    }
    // Union-find over nodes: predictions 0..P-1, ground truth P..P+G-1.
    std::vector<std::uint32_t> parent(num_pred + num_gt);
    std::iota(parent.begin(), parent.end(), 0U);
    for (const Edge& e : edges) {
        core::link_roots(parent, core::find_root(parent, e.pred),
                         core::find_root(parent, num_pred + e.gt));
    }
    OverlapGraph graph;
    std::vector<int> component_of_root(parent.size(), -1);
    for (const Edge& e : edges) {
        const std::uint32_t root = core::find_root(parent, e.pred);
        if (component_of_root[root] < 0) {
            component_of_root[root] = static_cast<int>(graph.components.size());
            graph.components.emplace_back();
        }
    }
    for (std::uint32_t node = 0; node < parent.size(); ++node) {
        const int c = component_of_root[core::find_root(parent, node)];
        if (c < 0) continue;
        OverlapComponent& component = graph.components[static_cast<std::size_t>(c)];
        if (node < num_pred) {
            component.preds.push_back(node);
        } else {
            component.gts.push_back(node - num_pred);
        }
    }
    for (OverlapComponent& component : graph.components) {
        std::stable_sort(component.preds.begin(), component.preds.end(),
                         [&](std::uint32_t a, std::uint32_t b) {
                             return frame.pred[a].score > frame.pred[b].score;
                         });
        component.iou.assign(component.preds.size() * component.gts.size(), 0.0);
    }
    for (const Edge& e : edges) {
        OverlapComponent& component = graph.components[static_cast<std::size_t>(
            component_of_root[core::find_root(parent, e.pred)])];
        const auto p = static_cast<std::size_t>(
            std::find(component.preds.begin(), component.preds.end(), e.pred) -
            component.preds.begin());
        const auto g = static_cast<std::size_t>(
            std::lower_bound(component.gts.begin(), component.gts.end(), e.gt) -
            component.gts.begin());
        component.iou[p * component.gts.size() + g] = e.iou;
    }
    return graph;
}

std::vector<Match> match_component(const OverlapComponent& component,
                                   const std::vector<char>& include_pred,
                                   const std::vector<char>& include_gt) {
    std::vector<std::size_t> rows;
    std::vector<std::size_t> cols;
    for (std::size_t p = 0; p < component.preds.size(); ++p) {
        if (include_pred[p]) rows.push_back(p);
    }
    for (std::size_t g = 0; g < component.gts.size(); ++g) {
        if (include_gt[g]) cols.push_back(g);
    }
    std::vector<Match> matches;
    if (rows.empty() || cols.empty()) return matches;
    std::vector<double> weights(rows.size() * cols.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
        for (std::size_t c = 0; c < cols.size(); ++c) {
            weights[r * cols.size() + c] = component.iou[rows[r] * component.gts.size() + cols[c]];
        }
    }
    for (const auto& [r, c] : max_weight_assignment(weights, rows.size(), cols.size())) {
        matches.push_back(
            {component.preds[rows[r]], component.gts[cols[c]], weights[r * cols.size() + c]});
    }
    return matches;
}

}  // namespace zopp::eval
