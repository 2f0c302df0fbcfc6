// SPDX-License-Identifier: MIT
#include "zopp/synth/camera_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "zopp/parallel/parallel_for.hpp"
#include "zopp/synth/rng.hpp"

namespace zopp::synth {
namespace {

constexpr double kFarM = 400.0;

double fract(double x) {
    return x - std::floor(x);
}

// Value noise in [-1, 1]: a hash per lattice cell, trilinear between cells.
double value_noise(const Eigen::Vector3d& p, double cell_m) {
    const Eigen::Vector3d q = p / cell_m;
    const Eigen::Vector3d f(fract(q.x()), fract(q.y()), fract(q.z()));
    const auto ix = static_cast<std::int64_t>(std::floor(q.x()));
    const auto iy = static_cast<std::int64_t>(std::floor(q.y()));
    const auto iz = static_cast<std::int64_t>(std::floor(q.z()));
    // One mix of the three lattice coordinates per corner (a spatial hash, then SplitMix64).
    auto corner = [&](std::int64_t dx, std::int64_t dy, std::int64_t dz) {
        const std::uint64_t key = static_cast<std::uint64_t>(ix + dx) * 0x9E3779B97F4A7C15ULL ^
                                  static_cast<std::uint64_t>(iy + dy) * 0xC2B2AE3D27D4EB4FULL ^
                                  static_cast<std::uint64_t>(iz + dz) * 0x165667B19E3779F9ULL;
        return 2.0 * hash_uniform(key) - 1.0;
    };
    const Eigen::Vector3d s =
        f.cwiseProduct(f).cwiseProduct(Eigen::Vector3d::Constant(3.0) - 2.0 * f);
    double result = 0.0;
    for (int dz = 0; dz <= 1; ++dz) {
        for (int dy = 0; dy <= 1; ++dy) {
            for (int dx = 0; dx <= 1; ++dx) {
                const double w = (dx ? s.x() : 1.0 - s.x()) * (dy ? s.y() : 1.0 - s.y()) *
                                 (dz ? s.z() : 1.0 - s.z());
                result += w * corner(dx, dy, dz);
            }
        }
    }
    return result;
}

Eigen::Vector3d sky_color(const Eigen::Vector3d& direction) {
    const double up = std::clamp(direction.z(), 0.0, 1.0);
    return Eigen::Vector3d(0.78, 0.84, 0.9) * (1.0 - up) + Eigen::Vector3d(0.32, 0.52, 0.85) * up;
}

// The pattern's change to the albedo at world point p on a surface with normal n.
Eigen::Vector3d patterned(const Material& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    Eigen::Vector3d albedo(m.albedo[0], m.albedo[1], m.albedo[2]);
    switch (m.pattern) {
        case Pattern::kWindows: {
            if (std::abs(n.z()) > 0.5) break;  // roofs
            const double u = p.x() * std::abs(n.y()) + p.y() * std::abs(n.x());
            const double fu = fract(u / 3.0);
            const double fz = fract(p.z() / 3.2);
            if (p.z() > 1.0 && fu > 0.22 && fu < 0.78 && fz > 0.3 && fz < 0.8) {
                albedo = Eigen::Vector3d(0.12, 0.15, 0.2);
            }
            break;
        }
        case Pattern::kStripes: {
            if (std::abs(n.z()) > 0.7) {  // paving slabs: darker joints every metre
                if (fract(p.x()) < 0.04 || fract(p.y()) < 0.04) albedo *= 0.7;
            } else if (fract(p.z() / 0.3) > 0.5 && fract(p.z() / 0.3) < 0.75) {
                albedo = Eigen::Vector3d(0.92, 0.92, 0.92);  // a cone's reflective band
            }
            break;
        }
        case Pattern::kLeaves:
            albedo *= 1.0 + 0.35 * value_noise(p, 0.15);
            break;
        case Pattern::kBark:
            albedo *= 1.0 + 0.25 * value_noise(Eigen::Vector3d(p.x(), p.y(), p.z() * 0.1), 0.05);
            break;
        case Pattern::kLamp:
        case Pattern::kPlain:
            break;
    }
    return albedo;
}

std::uint8_t to_byte(double linear, double noise) {
    const double srgb = std::sqrt(std::clamp(linear, 0.0, 1.0)) * 255.0 + noise;
    return static_cast<std::uint8_t>(std::clamp(std::lround(srgb), 0L, 255L));
}

}  // namespace

std::vector<Eigen::Vector3f> pixel_rays(const core::PinholeCamera& camera) {
    const auto w = static_cast<std::size_t>(camera.width_px());
    const auto h = static_cast<std::size_t>(camera.height_px());
    std::vector<Eigen::Vector3f> rays(w * h);
    for (std::size_t v = 0; v < h; ++v) {
        for (std::size_t u = 0; u < w; ++u) {
            const Eigen::Vector3d p = camera.unproject(
                Eigen::Vector2d(static_cast<double>(u), static_cast<double>(v)), 1.0);
            rays[v * w + u] = p.normalized().cast<float>();
        }
    }
    return rays;
}

CameraView render_camera(const Scene& scene,
                         std::size_t camera,
                         const std::vector<Eigen::Vector3f>& rays) {
    const World& world = scene.world();
    const CameraConfig& config = world.scenario.cameras;
    const core::CameraSensor& sensor = world.sensors.cameras[camera];
    const std::size_t frame = scene.frame();
    const core::SE3 T_world_camera =
        world.ego_poses[frame].T_world_vehicle * sensor.T_vehicle_camera;
    const auto w = static_cast<std::size_t>(sensor.model.width_px());
    const auto h = static_cast<std::size_t>(sensor.model.height_px());
    constexpr double kDeg = std::numbers::pi / 180.0;
    const Eigen::Vector3d sun(
        std::cos(config.sun_elevation_deg * kDeg) * std::cos(config.sun_azimuth_deg * kDeg),
        std::cos(config.sun_elevation_deg * kDeg) * std::sin(config.sun_azimuth_deg * kDeg),
        std::sin(config.sun_elevation_deg * kDeg));

    CameraView view;
    view.rgb.width_px = sensor.model.width_px();
    view.rgb.height_px = sensor.model.height_px();
    view.rgb.channels = 3;
    view.rgb.pixels.assign(w * h * 3, 0);
    view.instance.assign(w * h, 0);
    view.semantic.assign(w * h, 0);
    view.range_m.assign(w * h, std::numeric_limits<float>::infinity());

    parallel::parallel_for_all(h, [&](std::size_t v) {
        for (std::size_t u = 0; u < w; ++u) {
            const std::size_t i = v * w + u;
            const Ray ray{T_world_camera.translation(),
                          T_world_camera.rotation() * rays[i].cast<double>()};
            Eigen::Vector3d color;
            const auto hit = scene.cast(ray, kFarM);
            if (hit) {
                const Eigen::Vector3d p = ray.origin + hit->t * ray.direction;
                const Eigen::Vector3d albedo = patterned(hit->material, p, hit->normal);
                const double texture =
                    1.0 + config.texture_noise * (value_noise(p, 0.5) + 0.5 * value_noise(p, 0.08));
                if (hit->material.pattern == Pattern::kLamp) {
                    color = albedo;  // lamps and reflectors glow
                } else {
                    const double diffuse = std::max(0.0, hit->normal.dot(sun));
                    color = albedo * texture * (0.38 + 0.62 * diffuse);
                }
                const double haze = 1.0 - std::exp(-hit->t / 350.0);
                color = (1.0 - haze) * color + haze * sky_color(ray.direction);
                view.instance[i] = static_cast<std::uint16_t>(hit->instance);
                view.semantic[i] = static_cast<std::uint8_t>(hit->class_id);
                view.range_m[i] = static_cast<float>(hit->t);
            } else {
                color = sky_color(ray.direction);
            }
            const std::uint64_t key = hash_key(world.seed, frame, camera + 1000, i);
            for (int c = 0; c < 3; ++c) {
                const double noise =
                    config.pixel_noise * hash_normal_fast(key ^ static_cast<std::uint64_t>(c));
                view.rgb.pixels[3 * i + static_cast<std::size_t>(c)] = to_byte(color[c], noise);
            }
        }
    });
    return view;
}

}  // namespace zopp::synth
