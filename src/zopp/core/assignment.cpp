// SPDX-License-Identifier: MIT
#include "zopp/core/assignment.hpp"

#include <algorithm>
#include <limits>

namespace zopp::core {

std::vector<std::pair<std::size_t, std::size_t>> max_weight_assignment(
    const std::vector<double>& weights, std::size_t rows, std::size_t cols) {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    if (rows == 0 || cols == 0) return pairs;
    // The potential method needs n <= m: transpose if there are more rows than columns.
    const bool transposed = rows > cols;
    const std::size_t n = transposed ? cols : rows;
    const std::size_t m = transposed ? rows : cols;
    auto cost = [&](std::size_t i, std::size_t j) {  // 1-based, minimise -weight
        return transposed ? -weights[(j - 1) * cols + (i - 1)] : -weights[(i - 1) * cols + (j - 1)];
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> u(n + 1, 0.0);
    std::vector<double> v(m + 1, 0.0);
    std::vector<std::size_t> p(m + 1, 0);    // p[j]: row matched to column j (0 = none)
    std::vector<std::size_t> way(m + 1, 0);  // previous column on the augmenting path
    std::vector<double> minv(m + 1);
    std::vector<char> used(m + 1);
    for (std::size_t i = 1; i <= n; ++i) {
        p[0] = i;
        std::size_t j0 = 0;
        std::fill(minv.begin(), minv.end(), kInf);
        std::fill(used.begin(), used.end(), 0);
        do {
            used[j0] = 1;
            const std::size_t i0 = p[j0];
            double delta = kInf;
            std::size_t j1 = 0;
            for (std::size_t j = 1; j <= m; ++j) {
                if (used[j]) continue;
                const double reduced = cost(i0, j) - u[i0] - v[j];
                if (reduced < minv[j]) {
                    minv[j] = reduced;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (std::size_t j = 0; j <= m; ++j) {
                if (used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {
            const std::size_t j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    for (std::size_t j = 1; j <= m; ++j) {
        if (p[j] == 0) continue;
        const std::size_t row = transposed ? j - 1 : p[j] - 1;
        const std::size_t col = transposed ? p[j] - 1 : j - 1;
        if (weights[row * cols + col] > 0.0) pairs.emplace_back(row, col);
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

}  // namespace zopp::core
