// SPDX-License-Identifier: MIT
// Maximum-weight bipartite assignment (the Hungarian method, Kuhn-Munkres with potentials,
// O(n^2 m)). Waymo's matcher (metrics/matcher.cc, TYPE_HUNGARIAN) maximises the summed IoU over
// pairs at or above the class threshold; callers pass weight 0 for pairs below it.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace zopp::core {

/// weights: rows x cols, row-major, >= 0. Returns (row, col) pairs of an assignment of maximum
/// total weight, keeping only pairs with weight > 0, sorted by row. Deterministic.
[[nodiscard]] std::vector<std::pair<std::size_t, std::size_t>> max_weight_assignment(
    const std::vector<double>& weights, std::size_t rows, std::size_t cols);

}  // namespace zopp::core
