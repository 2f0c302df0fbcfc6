// SPDX-License-Identifier: MIT
#include "zopp/synth/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "zopp/parallel/parallel_for.hpp"
#include "zopp/synth/rng.hpp"

namespace zopp::synth {
namespace {

// Azimuth from +x counter-clockwise; odd beams are offset by half a step, as the firing times
// of real beams are staggered. Tabulated once per sweep: [parity * steps + a].
struct AzimuthTable {
    std::vector<double> cos;
    std::vector<double> sin;
};

AzimuthTable azimuth_table(std::size_t steps) {
    AzimuthTable t{std::vector<double>(2 * steps), std::vector<double>(2 * steps)};
    for (std::size_t parity = 0; parity < 2; ++parity) {
        for (std::size_t a = 0; a < steps; ++a) {
            const double azimuth = 2.0 * std::numbers::pi *
                                   (static_cast<double>(a) + 0.5 * static_cast<double>(parity)) /
                                   static_cast<double>(steps);
            t.cos[parity * steps + a] = std::cos(azimuth);
            t.sin[parity * steps + a] = std::sin(azimuth);
        }
    }
    return t;
}

// The beams' points in beam order.
LidarSweep concatenate(const std::vector<LidarSweep>& per_beam) {
    LidarSweep sweep;
    std::size_t total = 0;
    for (const LidarSweep& beam : per_beam)
        total += beam.cloud.size();
    sweep.cloud.points.reserve(total);
    sweep.labels.reserve(total);
    for (const LidarSweep& beam : per_beam) {
        sweep.cloud.points.insert(sweep.cloud.points.end(), beam.cloud.points.begin(),
                                  beam.cloud.points.end());
        sweep.labels.insert(sweep.labels.end(), beam.labels.begin(), beam.labels.end());
    }
    return sweep;
}

}  // namespace

double beam_elevation_deg(const LidarConfig& config, std::size_t b) {
    const auto beams = static_cast<std::size_t>(config.beams);
    if (beams == 1) return config.max_elevation_deg;
    return config.max_elevation_deg - (config.max_elevation_deg - config.min_elevation_deg) *
                                          static_cast<double>(b) / static_cast<double>(beams - 1);
}

std::vector<double> beam_elevations_deg(const LidarConfig& config) {
    std::vector<double> e;
    for (std::size_t b = static_cast<std::size_t>(config.beams); b-- > 0;)
        e.push_back(beam_elevation_deg(config, b));
    return e;
}

LidarSweep simulate_lidar(const Scene& scene) {
    const World& world = scene.world();
    const LidarConfig& config = world.scenario.lidar;
    const std::size_t frame = scene.frame();
    const core::SE3& T_world_vehicle = world.ego_poses[frame].T_world_vehicle;
    const core::SE3& T_vehicle_lidar = world.sensors.lidars.front().T_vehicle_lidar;
    const core::SE3 T_world_lidar = T_world_vehicle * T_vehicle_lidar;
    const Eigen::Matrix3d R_vehicle_lidar = T_vehicle_lidar.rotation();
    const auto beams = static_cast<std::size_t>(config.beams);
    const auto steps = static_cast<std::size_t>(config.azimuth_steps);
    constexpr double kDeg = std::numbers::pi / 180.0;

    const AzimuthTable azimuths = azimuth_table(steps);
    std::vector<LidarSweep> per_beam(beams);
    parallel::parallel_for_all(beams, [&](std::size_t b) {
        const double elevation = beam_elevation_deg(config, b) * kDeg;
        const double cos_elevation = std::cos(elevation);
        const double sin_elevation = std::sin(elevation);
        LidarSweep& out = per_beam[b];
        out.cloud.points.reserve(steps);
        out.labels.reserve(steps);
        for (std::size_t a = 0; a < steps; ++a) {
            const std::uint64_t ray_index = b * steps + a;
            const std::uint64_t key = hash_key(world.seed, frame, ray_index);
            const std::size_t slot = (b % 2) * steps + a;
            const Eigen::Vector3d d_lidar(cos_elevation * azimuths.cos[slot],
                                          cos_elevation * azimuths.sin[slot], sin_elevation);
            const Ray ray{T_world_lidar.translation(), T_world_lidar.rotation() * d_lidar};
            const auto hit = scene.cast(ray, config.max_range_m);
            if (!hit || hit->t < config.min_range_m) continue;
            const double cos_incidence = std::clamp(-hit->normal.dot(ray.direction), 0.0, 1.0);
            const double reflectance = hit->material.reflectance;
            // Dropout: a base rate, plus weak returns (dark or grazing surfaces, far away).
            const double weak = std::max(0.0, 0.12 - reflectance * cos_incidence);
            const double far = std::pow(hit->t / config.max_range_m, 4.0) * (1.0 - reflectance);
            const double p_drop = config.dropout + 0.8 * weak + 0.5 * far;
            if (hash_uniform(key ^ 0xD40F) < p_drop) continue;
            const double noise =
                std::clamp(hash_normal_fast(key ^ 0x4A63), -3.0, 3.0) * config.range_noise_m;
            const double range = hit->t + noise;
            const Eigen::Vector3d p_vehicle =
                T_vehicle_lidar.translation() + R_vehicle_lidar * (range * d_lidar);
            const double intensity =
                std::clamp(reflectance * (0.35 + 0.65 * cos_incidence) +
                               config.intensity_noise * hash_normal_fast(key ^ 0x1A7E),
                           0.0, 1.0);
            out.cloud.points.push_back(
                {static_cast<float>(p_vehicle.x()), static_cast<float>(p_vehicle.y()),
                 static_cast<float>(p_vehicle.z()), static_cast<float>(intensity)});
            out.labels.push_back({static_cast<std::uint16_t>(hit->class_id), 0, hit->instance});
        }
    });

    LidarSweep sweep = concatenate(per_beam);
    sweep.rays = beams * steps;
    return sweep;
}

}  // namespace zopp::synth
