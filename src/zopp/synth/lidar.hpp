// SPDX-License-Identifier: MIT
// The spinning LiDAR: beams evenly spaced over [min, max] elevation, azimuth_steps rays per beam
// per revolution, one return per ray (the first surface), range noise, dropout and intensity from
// the material's reflectance and the incidence angle. The sweep is instantaneous (the world is
// frozen at the frame's time), i.e. motion-compensated, as datasets deliver their points.
#pragma once

#include <cstddef>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/synth/scene.hpp"

namespace zopp::synth {

struct LidarSweep {
    core::PointCloud cloud;                ///< vehicle frame, beam-major then azimuth order
    std::vector<core::PointLabel> labels;  ///< one per point
    std::size_t rays = 0;                  ///< rays cast (returns + misses + dropouts)
};

/// The elevation (degrees, in the LiDAR's frame) of beam b (0: the highest) of the scenario's
/// LiDAR: evenly spaced from max_elevation_deg down to min_elevation_deg.
[[nodiscard]] double beam_elevation_deg(const LidarConfig& config, std::size_t b);

/// Every beam's elevation, ascending: the beam table `zopp synth` writes to sequence.json.
[[nodiscard]] std::vector<double> beam_elevations_deg(const LidarConfig& config);

/// Casts every ray of the scenario's LiDAR at the scene's frame. Per-ray noise comes from
/// counter-based hashes of (seed, frame, ray), so the result is the same on any thread count.
[[nodiscard]] LidarSweep simulate_lidar(const Scene& scene);

}  // namespace zopp::synth
