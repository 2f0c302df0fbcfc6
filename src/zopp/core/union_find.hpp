// SPDX-License-Identifier: MIT
// The union-find that the clustering code shares (lift's DBSCAN and cluster split, the boxes
// stage's largest cluster, the evaluator's overlap graph): a parent array where a root is its
// own parent.
#pragma once

#include <algorithm>
#include <vector>

namespace zopp::core {

/// The root of i's set, halving the path on the way.
template <typename Index>
[[nodiscard]] Index find_root(std::vector<Index>& parent, Index i) {
    while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
    return i;
}

/// Joins the sets of roots a and b under the lower index, so that a set's root, and any
/// numbering by roots, is its lowest member: the same whatever the order of the joins.
template <typename Index>
void link_roots(std::vector<Index>& parent, Index a, Index b) {
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

}  // namespace zopp::core
