// SPDX-License-Identifier: MIT
#include "zopp/boxes/trim.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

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

}  // namespace zopp::boxes
