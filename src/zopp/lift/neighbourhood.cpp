// SPDX-License-Identifier: MIT
#include "zopp/lift/neighbourhood.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::lift {

double median_k_distance_m(std::span<const Eigen::Vector3f> points,
                           std::size_t k,
                           std::size_t max_samples,
                           std::vector<float>& scratch,
                           std::vector<float>& samples) {
    const std::size_t n = points.size();
    if (k == 0 || n <= k || max_samples == 0) return 0.0;
    const std::size_t step = (n + max_samples - 1) / max_samples;
    samples.clear();
    for (std::size_t s = 0; s < n; s += step) {
        scratch.clear();
        for (std::size_t j = 0; j < n; ++j)
            if (j != s) scratch.push_back((points[j] - points[s]).squaredNorm());
        const auto kth = scratch.begin() + static_cast<std::ptrdiff_t>(k - 1);
        std::nth_element(scratch.begin(), kth, scratch.end());
        samples.push_back(*kth);
    }
    const auto mid = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
    std::nth_element(samples.begin(), mid, samples.end());
    return std::sqrt(static_cast<double>(*mid));
}

}  // namespace zopp::lift
