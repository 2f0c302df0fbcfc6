// SPDX-License-Identifier: MIT
// A deterministic Waymo-scale sweep for benchmarks: 64 beams x 2650 azimuths (~170k points,
// the size of a Waymo top-LiDAR return), ranges 2-75 m.
#pragma once

#include <cmath>
#include <numbers>
#include <utility>

#include "zopp/core/occupancy_grid.hpp"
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

/// An Occ3D-size ground-truth grid (a fifth of the voxels occupied over all classes, two thirds
/// camera-visible, cars moving) and a prediction that relabels every 11th voxel as road.
inline std::pair<core::OccupancyGrid, core::OccupancyGrid> eval_grids() {
    core::OccupancyGrid gt = core::OccupancyGrid::empty(core::GridSpec{});
    for (std::size_t i = 0; i < gt.num_voxels(); ++i) {
        gt.semantics[i] = static_cast<std::uint8_t>(i % 97 < 20 ? i % 23 : 0);
        gt.mask_camera[i] = i % 3 != 0;
        if (gt.semantics[i] == 1) gt.flow[2 * i] = 5.0F;
    }
    core::OccupancyGrid pred = gt;
    for (std::size_t i = 0; i < pred.num_voxels(); i += 11)
        pred.semantics[i] = 18;
    return {std::move(gt), std::move(pred)};
}

}  // namespace zopp::bench
