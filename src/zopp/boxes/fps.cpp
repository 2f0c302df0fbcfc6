// SPDX-License-Identifier: MIT
#include "zopp/boxes/fps.hpp"

#include <limits>
#include <numeric>

namespace zopp::boxes {

std::vector<std::size_t> farthest_point_sampling(std::span<const Eigen::Vector3d> points,
                                                 std::size_t k,
                                                 std::vector<double>& scratch) {
    std::vector<std::size_t> chosen;
    const std::size_t n = points.size();
    if (n == 0 || k == 0) return chosen;
    if (k >= n) {
        chosen.resize(n);
        std::iota(chosen.begin(), chosen.end(), std::size_t{0});
        return chosen;
    }
    chosen.reserve(k);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : points)
        centroid += p;
    centroid /= static_cast<double>(n);
    std::size_t first = 0;
    double far = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = (points[i] - centroid).squaredNorm();
        if (d > far) {
            far = d;
            first = i;
        }
    }
    scratch.assign(n, std::numeric_limits<double>::infinity());
    std::size_t current = first;
    for (std::size_t j = 0; j < k; ++j) {
        chosen.push_back(current);
        const Eigen::Vector3d& c = points[current];
        std::size_t next = 0;
        double next_d = -1.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double d = (points[i] - c).squaredNorm();
            if (d < scratch[i]) scratch[i] = d;
            if (scratch[i] > next_d) {
                next_d = scratch[i];
                next = i;
            }
        }
        current = next;
    }
    return chosen;
}

}  // namespace zopp::boxes
