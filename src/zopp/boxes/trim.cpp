// SPDX-License-Identifier: MIT
#include "zopp/boxes/trim.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace zopp::boxes {

TrimmedInterval trimmed_interval(std::vector<double>& values,
                                 double fraction,
                                 double gap_m,
                                 double margin_m) {
    if (values.empty()) return {};
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    const auto rank = [n](double q) {
        return static_cast<std::size_t>(
            std::lround(std::clamp(q, 0.0, 1.0) * static_cast<double>(n - 1)));
    };
    std::size_t lo = rank(fraction), hi = rank(1.0 - fraction);
    if (gap_m > 0.0) {
        while (lo > 0 && values[lo] - values[lo - 1] <= gap_m)
            --lo;
        while (hi + 1 < n && values[hi + 1] - values[hi] <= gap_m)
            ++hi;
    }
    return {values[lo] - margin_m, values[hi] + margin_m};
}

TrimmedInterval split_oversized(std::span<const double> sorted,
                                TrimmedInterval interval,
                                double max_extent_m,
                                double gap_m,
                                double margin_m) {
    if (sorted.empty() || gap_m <= 0.0) return interval;
    const double median = sorted[sorted.size() / 2];
    while (interval.hi - interval.lo - 2.0 * margin_m > max_extent_m) {
        // The widest gap between neighbours inside the interval.
        double widest = 0.0;
        std::size_t at = 0;
        for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
            if (sorted[i] < interval.lo + margin_m || sorted[i + 1] > interval.hi - margin_m)
                continue;
            if (sorted[i + 1] - sorted[i] > widest) {
                widest = sorted[i + 1] - sorted[i];
                at = i;
            }
        }
        if (widest <= gap_m) break;  // one continuous surface: nothing to split
        if (sorted[at] >= median)
            interval.hi = sorted[at] + margin_m;
        else
            interval.lo = sorted[at + 1] - margin_m;
    }
    return interval;
}

}  // namespace zopp::boxes
