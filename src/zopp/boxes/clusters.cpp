// SPDX-License-Identifier: MIT
#include "zopp/boxes/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace zopp::boxes::detail {

void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s) {
    out.clear();
    if (points.size() < 5 || gap_m <= 0.0) {
        out = points;
        return;
    }
    // Cell of each point, cells sorted and deduplicated; union-find over neighbouring cells.
    auto& cells = s.cells;
    cells.clear();
    for (const Eigen::Vector3d& p : points)
        cells.emplace_back(static_cast<long>(std::floor(p.x() / gap_m)),
                           static_cast<long>(std::floor(p.y() / gap_m)));
    auto& unique = s.unique_cells;
    unique = cells;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    std::vector<std::size_t> parent(unique.size());
    for (std::size_t i = 0; i < parent.size(); ++i)
        parent[i] = i;
    const auto find = [&](std::size_t i) {
        while (parent[i] != i)
            i = parent[i] = parent[parent[i]];
        return i;
    };
    for (std::size_t i = 0; i < unique.size(); ++i) {
        for (long dx = -1; dx <= 1; ++dx) {
            for (long dy = -1; dy <= 1; ++dy) {
                const std::pair<long, long> n(unique[i].first + dx, unique[i].second + dy);
                const auto it = std::lower_bound(unique.begin(), unique.end(), n);
                if (it == unique.end() || *it != n) continue;
                const std::size_t a = find(i),
                                  b = find(static_cast<std::size_t>(it - unique.begin()));
                if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
        }
    }
    std::vector<std::size_t> count(unique.size(), 0);
    std::vector<std::size_t> root_of_point(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        const auto it = std::lower_bound(unique.begin(), unique.end(), cells[k]);
        root_of_point[k] = find(static_cast<std::size_t>(it - unique.begin()));
        ++count[root_of_point[k]];
    }
    std::size_t best = 0;
    for (std::size_t r = 0; r < count.size(); ++r)
        if (count[r] > count[best]) best = r;
    for (std::size_t k = 0; k < points.size(); ++k)
        if (root_of_point[k] == best) out.push_back(points[k]);
}

TrackPoints clustered(const TrackPoints& track,
                      std::span<const FrameContext> frames,
                      const BoxesConfig& config,
                      BoxesCounts& counts) {
    Scratch s;
    TrackPoints kept;
    kept.id = track.id;
    kept.class_id = track.class_id;
    for (const ObjectFrame& f : track.frames) {
        if (f.points.empty() || f.frame >= frames.size()) continue;
        ObjectFrame g;
        g.frame = f.frame;
        largest_cluster(f.points, config.cluster_gap_m, g.points, s);
        counts.outlier_points += f.points.size() - g.points.size();
        if (!g.points.empty()) kept.frames.push_back(std::move(g));
    }
    return kept;
}

}  // namespace zopp::boxes::detail
