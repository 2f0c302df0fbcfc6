// SPDX-License-Identifier: MIT
#include "zopp/boxes/beam_floor.hpp"

#include <cmath>
#include <limits>

namespace zopp::boxes {

double beam_floor_z(const Eigen::Vector3d& p_vehicle,
                    std::span<const LidarBeams> lidars,
                    double gap_rad) {
    double floor = -std::numeric_limits<double>::infinity();
    for (const LidarBeams& l : lidars) {
        const Eigen::Vector3d q = l.T_vehicle_lidar.inverse() * p_vehicle;
        const double r = q.head<2>().norm();
        const double e = std::atan2(q.z(), r);
        for (const double b : l.elevations_rad) {
            if (std::abs(b - e) <= gap_rad) continue;  // p's own beam
            const double z =
                (l.T_vehicle_lidar * Eigen::Vector3d(q.x(), q.y(), r * std::tan(b))).z();
            if (z < p_vehicle.z() && z > floor) floor = z;
        }
    }
    return floor;
}

}  // namespace zopp::boxes
