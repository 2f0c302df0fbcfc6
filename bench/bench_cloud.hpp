// SPDX-License-Identifier: MIT
// A deterministic Waymo-scale sweep for benchmarks: 64 beams x 2650 azimuths (~170k points,
// the size of a Waymo top-LiDAR return), ranges 2-75 m.
#pragma once

#include <cmath>
#include <numbers>

#include "zopp/core/point_cloud.hpp"

namespace zopp::bench {

inline core::PointCloud waymo_scale_cloud() {
    core::PointCloud cloud;
    constexpr int kBeams = 64;
    constexpr int kAzimuths = 2650;
    cloud.points.reserve(kBeams * kAzimuths);
    for (int b = 0; b < kBeams; ++b) {
        const double inclination = (-17.6 + 20.0 * b / (kBeams - 1)) * std::numbers::pi / 180.0;
        for (int a = 0; a < kAzimuths; ++a) {
            const double azimuth = 2.0 * std::numbers::pi * a / kAzimuths;
            const double range = 2.0 + std::fmod(0.37 * a + 1.3 * b, 73.0);
            cloud.points.push_back(
                {static_cast<float>(range * std::cos(inclination) * std::cos(azimuth)),
                 static_cast<float>(range * std::cos(inclination) * std::sin(azimuth)),
                 static_cast<float>(2.1 + range * std::sin(inclination)),
                 static_cast<float>((a + b) % 256)});
        }
    }
    return cloud;
}

}  // namespace zopp::bench
