// SPDX-License-Identifier: MIT
#include "zopp/boxes/motion.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace zopp::boxes {

namespace {

// Extent of the projections after dropping `trim` of them at each end.
double trimmed_extent(std::vector<double>& values, double trim, std::size_t min_points) {
    if (values.empty()) return 0.0;
    std::size_t k = 0;
    if (values.size() >= min_points)
        k = static_cast<std::size_t>(trim * static_cast<double>(values.size()));
    const auto lo = values.begin() + static_cast<std::ptrdiff_t>(k);
    const auto hi = values.end() - 1 - static_cast<std::ptrdiff_t>(k);
    std::nth_element(values.begin(), lo, values.end());
    const double low = *lo;
    std::nth_element(values.begin(), hi, values.end());
    return *hi - low;
}

Eigen::Vector2d major_axis(const Eigen::Matrix2d& cov) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
    Eigen::Vector2d d = solver.eigenvectors().col(1);  // largest eigenvalue last
    if (!d.allFinite() || d.norm() < 1e-9) return Eigen::Vector2d::UnitX();
    return d.normalized();
}

}  // namespace

MotionEstimate classify_motion(std::span<const std::vector<Eigen::Vector3d>> frames,
                               const MotionConfig& config) {
    MotionEstimate out;
    std::vector<Eigen::Vector2d> centroids;
    for (const auto& f : frames) {
        if (f.empty()) continue;
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const Eigen::Vector3d& p : f)
            c += p.head<2>();
        centroids.push_back(c / static_cast<double>(f.size()));
    }
    if (centroids.size() <= 1) {
        out.single_frame = true;
        return out;
    }
    // Direction: the major axis of the centroids' spread (the direction of travel if moving).
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& c : centroids)
        mean += c;
    mean /= static_cast<double>(centroids.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& c : centroids)
        cov += (c - mean) * (c - mean).transpose();
    out.direction = major_axis(cov);

    std::vector<double> all, one;
    double largest_frame = 0.0;
    for (const auto& f : frames) {
        one.clear();
        for (const Eigen::Vector3d& p : f) {
            const double v = out.direction.dot(p.head<2>());
            one.push_back(v);
            all.push_back(v);
        }
        largest_frame = std::max(largest_frame,
                                 trimmed_extent(one, config.trim_fraction, config.trim_min_points));
    }
    const double aggregate = trimmed_extent(all, config.trim_fraction, config.trim_min_points);
    out.spread_m = aggregate - largest_frame;
    out.state = out.spread_m > config.static_max_spread_m ? core::MotionState::kDynamic
                                                          : core::MotionState::kStatic;
    return out;
}

}  // namespace zopp::boxes
