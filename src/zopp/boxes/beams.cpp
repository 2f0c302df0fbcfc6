// SPDX-License-Identifier: MIT
#include "zopp/boxes/beams.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zopp::boxes {

namespace {

// The common spinning LiDARs have 16 to 128 beams; a frame's beams are counted, this only sets
// what "a beam's average share" means for BeamConfig::min_share.
constexpr double kTypicalBeams = 64.0;

double median_of(std::vector<double>::const_iterator a, std::vector<double>::const_iterator b) {
    return *(a + (b - a) / 2);  // sorted input
}

}  // namespace

std::vector<double> estimate_beam_elevations(std::span<const core::PointXYZI> points_vehicle,
                                             const core::SE3& T_vehicle_lidar,
                                             const BeamConfig& config) {
    const core::SE3 T_lidar_vehicle = T_vehicle_lidar.inverse();
    std::vector<double> e;
    e.reserve(points_vehicle.size());
    for (const core::PointXYZI& p : points_vehicle) {
        const Eigen::Vector3d q = T_lidar_vehicle * Eigen::Vector3d(p.x, p.y, p.z);
        const double r = q.head<2>().norm();
        if (r >= config.min_range_m && q.allFinite()) e.push_back(std::atan2(q.z(), r));
    }
    std::vector<double> beams;
    if (e.size() < 100) return beams;
    std::sort(e.begin(), e.end());
    const double min_count = config.min_share * static_cast<double>(e.size()) / kTypicalBeams;
    std::size_t start = 0;
    for (std::size_t i = 1; i <= e.size(); ++i) {
        if (i < e.size() && e[i] - e[i - 1] <= config.gap_rad) continue;
        if (static_cast<double>(i - start) >= min_count)
            beams.push_back(median_of(e.begin() + static_cast<std::ptrdiff_t>(start),
                                      e.begin() + static_cast<std::ptrdiff_t>(i)));
        start = i;
    }
    return beams;
}

double beam_ceiling_z(const Eigen::Vector3d& p_vehicle,
                      std::span<const LidarBeams> lidars,
                      double gap_rad) {
    double ceiling = std::numeric_limits<double>::infinity();
    for (const LidarBeams& l : lidars) {
        if (l.elevations_rad.empty()) continue;
        const Eigen::Vector3d q = l.T_vehicle_lidar.inverse() * p_vehicle;
        const double r = q.head<2>().norm();
        const double e = std::atan2(q.z(), r);
        // The next beam clearly above p's: p itself lies on a beam within its spread.
        const auto it =
            std::upper_bound(l.elevations_rad.begin(), l.elevations_rad.end(), e + gap_rad);
        if (it == l.elevations_rad.end()) continue;  // p is at or above this LiDAR's top beam
        const Eigen::Vector3d over(q.x(), q.y(), r * std::tan(*it));
        ceiling = std::min(ceiling, (l.T_vehicle_lidar * over).z());
    }
    return ceiling;
}

}  // namespace zopp::boxes
