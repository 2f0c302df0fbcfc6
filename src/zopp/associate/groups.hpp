// SPDX-License-Identifier: MIT
// The groups of tracks that association builds: a union-find with member lists, and the rule
// that keeps two tracks of one camera seen at the same time apart.
#pragma once

#include <cstddef>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#include "zopp/associate/association.hpp"

namespace zopp::associate::detail {

// Union-find over tracks, with member lists for the conflict check.
struct Groups {
    std::vector<std::size_t> parent;
    std::vector<std::vector<std::size_t>> members;

    explicit Groups(std::size_t n) : parent(n), members(n) {
        std::iota(parent.begin(), parent.end(), std::size_t{0});
        for (std::size_t i = 0; i < n; ++i)
            members[i] = {i};
    }
    std::size_t find(std::size_t i) {
        while (parent[i] != i) {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        return i;
    }
    void join(std::size_t a, std::size_t b) {  // roots; the smaller index stays the root
        if (b < a) std::swap(a, b);
        parent[b] = a;
        members[a].insert(members[a].end(), members[b].begin(), members[b].end());
        members[b].clear();
    }
};

/// Whether two tracks of one camera share a frame (they cannot be one object).
[[nodiscard]] bool tracks_conflict(const TrackObservations& a, const TrackObservations& b);

/// Whether groups ra and rb (roots) hold two tracks that conflict.
[[nodiscard]] bool groups_conflict(Groups& groups,
                                   std::span<const TrackObservations> tracks,
                                   std::size_t ra,
                                   std::size_t rb);

}  // namespace zopp::associate::detail
