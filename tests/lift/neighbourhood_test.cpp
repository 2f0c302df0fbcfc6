// SPDX-License-Identifier: MIT
// The k-distance on a grid (neighbourhood.hpp) against comparing every pair: the same value,
// bit for bit, on volumes, surfaces, lines, duplicates and clouds of very different spread.
#include "zopp/lift/neighbourhood.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace zopp::lift {
namespace {

// The reference: every pair (the implementation before the grid).
double brute_force(const std::vector<Eigen::Vector3f>& pts,
                   std::size_t k,
                   double q,
                   std::size_t max_samples) {
    const std::size_t n = pts.size();
    if (k == 0 || n <= k) return 0.0;
    const std::size_t step = (n + max_samples - 1) / max_samples;
    std::vector<float> samples;
    for (std::size_t s = 0; s < n; s += step) {
        std::vector<float> d;
        for (std::size_t j = 0; j < n; ++j)
            if (j != s) d.push_back((pts[j] - pts[s]).squaredNorm());
        std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k - 1), d.end());
        samples.push_back(d[k - 1]);
    }
    const auto rank = static_cast<std::size_t>(q * static_cast<double>(samples.size() - 1) + 0.5);
    std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(rank),
                     samples.end());
    return std::sqrt(static_cast<double>(samples[rank]));
}

std::vector<Eigen::Vector3f> cloud(int shape, std::size_t n, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0F, 1.0F);
    std::vector<Eigen::Vector3f> pts;
    for (std::size_t i = 0; i < n; ++i) {
        const float a = u(rng), b = u(rng), c = u(rng);
        switch (shape) {
            case 0:
                pts.emplace_back(3.0F * a, 1.0F * b, 0.8F * c);
                break;  // a volume
            case 1:
                pts.emplace_back(20.0F + 2.0F * a, 0.9F * b, 0.0F);
                break;  // a plane
            case 2:
                pts.emplace_back(5.0F * a, 0.0F, 1.0F);
                break;  // a line (one ring)
            case 3:
                pts.emplace_back(std::round(a * 3.0F), 0.0F, std::round(b * 2.0F));
                break;
            default:  // a tight cluster and a far stray: very uneven density
                pts.emplace_back(i == 0 ? Eigen::Vector3f(40.0F, -30.0F, 5.0F)
                                        : Eigen::Vector3f(0.05F * a, 0.05F * b, 0.05F * c));
        }
    }
    return pts;
}

TEST(KDistance, GridEqualsEveryPair) {
    std::mt19937 rng(7);
    KDistanceWorkspace ws;
    for (int shape = 0; shape < 5; ++shape) {
        for (const std::size_t n : {5U, 6U, 40U, 700U, 3000U}) {
            const std::vector<Eigen::Vector3f> pts = cloud(shape, n, rng);
            for (const std::size_t k : {1U, 4U, 9U}) {
                for (const double q : {0.0, 0.5, 1.0}) {
                    EXPECT_EQ(k_distance_quantile_m(pts, k, q, 256, ws),
                              brute_force(pts, k, q, 256))
                        << "shape " << shape << " n " << n << " k " << k << " q " << q;
                }
            }
        }
    }
}

TEST(KDistance, TooFewPointsGiveZero) {
    KDistanceWorkspace ws;
    const std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    EXPECT_EQ(k_distance_quantile_m(pts, 4, 0.5, 256, ws), 0.0);
    EXPECT_EQ(k_distance_quantile_m(pts, 0, 0.5, 256, ws), 0.0);
    EXPECT_DOUBLE_EQ(k_distance_quantile_m(pts, 1, 0.5, 256, ws), 1.0);
    EXPECT_THROW((void)k_distance_quantile_m(pts, 17, 0.5, 256, ws), std::invalid_argument);
}

}  // namespace
}  // namespace zopp::lift
