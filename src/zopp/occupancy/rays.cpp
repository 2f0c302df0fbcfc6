// SPDX-License-Identifier: MIT
#include "zopp/occupancy/rays.hpp"

#include <array>
#include <atomic>
#include <stdexcept>

#include "zopp/core/grid_trace.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

// The six strides of a step through the grid (+x, -x, +y, -y, +z, -z) in linear indices.
std::array<std::int64_t, 6> step_strides(const std::array<std::size_t, 3>& dims) {
    const auto sx = static_cast<std::int64_t>(dims[1] * dims[2]);
    const auto sy = static_cast<std::int64_t>(dims[2]);
    return {sx, -sx, sy, -sy, 1, -1};
}

std::uint8_t step_code(std::int64_t delta, const std::array<std::int64_t, 6>& strides) {
    for (std::size_t k = 0; k < strides.size(); ++k)
        if (strides[k] == delta) return static_cast<std::uint8_t>(k);
    throw std::logic_error("camera ray: a step that is not to a neighbouring voxel");
}

// Appends one ray's walk from origin along direction (unit) to the grid's edge.
void add_path(const core::GridSpec& spec,
              const std::array<std::size_t, 3>& dims,
              const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction,
              CameraRays& rays) {
    const std::array<std::int64_t, 6> strides = step_strides(dims);
    const double reach_m = (spec.max_m - spec.min_m).norm() * 2.0;
    std::uint32_t start = CameraRays::kMisses;
    std::int64_t previous = 0;
    core::trace_segment(spec, dims, origin, origin + reach_m * direction, [&](std::size_t v, bool) {
        const auto linear = static_cast<std::int64_t>(v);
        if (start == CameraRays::kMisses) {
            start = static_cast<std::uint32_t>(v);
        } else {
            rays.steps.push_back(step_code(linear - previous, strides));
        }
        previous = linear;
        return true;
    });
    rays.start.push_back(start);
    rays.offsets.push_back(static_cast<std::uint32_t>(rays.steps.size()));
}

CameraRays rays_of(const core::CameraSensor& camera,
                   int stride_px,
                   int max_rays,
                   const core::GridSpec& spec) {
    const std::array<std::size_t, 3> dims = spec.dims();
    CameraRays rays;
    rays.offsets.push_back(0);
    const Eigen::Vector3d origin = camera.T_vehicle_camera.translation();
    const int w = camera.model.width_px();
    const int h = camera.model.height_px();
    int stride = stride_px;
    while (static_cast<long>(w / stride) * static_cast<long>(h / stride) > max_rays)
        ++stride;
    for (int v = stride / 2; v < h; v += stride) {
        for (int u = stride / 2; u < w; u += stride) {
            const Eigen::Vector3d d = camera.model.unproject(
                Eigen::Vector2d(static_cast<double>(u), static_cast<double>(v)), 1.0);
            add_path(spec, dims, origin, (camera.T_vehicle_camera.rotation() * d).normalized(),
                     rays);
        }
    }
    return rays;
}

}  // namespace

std::vector<CameraRays> camera_rays(std::span<const core::CameraSensor> cameras,
                                    int stride_px,
                                    int max_rays,
                                    const core::GridSpec& spec) {
    std::vector<CameraRays> out;
    for (const core::CameraSensor& camera : cameras)
        out.push_back(rays_of(camera, stride_px, max_rays, spec));
    return out;
}

namespace {

// Sets bit in a flag byte that several threads may set (see mark).
void mark_bit(std::uint8_t& flags, std::uint8_t seen, std::uint8_t bit) {
    if ((seen & bit) != 0) return;
    std::atomic_ref<std::uint8_t>(flags).fetch_or(bit, std::memory_order_relaxed);
}

// The flags of every voxel before tracing: which hold a static surface.
void reset_evidence(const StaticSurfaces& surfaces, std::size_t voxels, LidarEvidence& evidence) {
    evidence.passes.assign(voxels, 0);
    evidence.flags.resize(voxels);
    for (std::size_t v = 0; v < voxels; ++v)
        evidence.flags[v] = surfaces.present[v] != 0 ? LidarEvidence::kStaticSurface : 0;
}

}  // namespace

void trace_lidar(std::span<const core::LidarSensor> lidars,
                 std::span<const core::PointCloud> clouds,
                 const StaticSurfaces& surfaces,
                 std::uint32_t carve_min_passes,
                 float carve_radius_m,
                 core::OccupancyGrid& grid,
                 LidarEvidence& evidence) {
    const std::size_t n = grid.num_voxels();
    reset_evidence(surfaces, n, evidence);
    const float r2 = carve_radius_m * carve_radius_m;
    const std::uint8_t carve_bit = carve_min_passes > 0 ? LidarEvidence::kStaticSurface : 0;
    for (std::size_t l = 0; l < clouds.size(); ++l) {
        const core::PointCloud& cloud = clouds[l];
        const Eigen::Vector3d sensor = lidars[l].T_vehicle_lidar.translation();
        const Eigen::Vector3f sensor_f = sensor.cast<float>();
        parallel::parallel_ranges(cloud.size(), 2048, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const Eigen::Vector3f p = cloud.xyz(i);
                const Eigen::Vector3f d = p - sensor_f;
                const float length = d.norm();
                if (!(length > 1e-6F)) continue;
                const Eigen::Vector3f dir = d / length;
                auto visit = [&](std::size_t v, bool last) {
                    const std::uint8_t seen = std::atomic_ref<std::uint8_t>(evidence.flags[v])
                                                  .load(std::memory_order_relaxed);
                    mark_bit(evidence.flags[v], seen,
                             last ? LidarEvidence::kEnds : LidarEvidence::kCrossed);
                    // Only passes >= carve_min_passes counts: a voxel that has them needs no
                    // more (the same decision, without the test).
                    if (!last && (seen & carve_bit) != 0 &&
                        std::atomic_ref<std::uint32_t>(evidence.passes[v])
                                .load(std::memory_order_relaxed) < carve_min_passes) {
                        const Eigen::Vector3f m = surfaces.mean[v] - sensor_f;
                        const float t = m.dot(dir);
                        if (t > 0.0F && t < length - 2.0F * carve_radius_m &&
                            (m - t * dir).squaredNorm() < r2) {
                            std::atomic_ref<std::uint32_t>(evidence.passes[v])
                                .fetch_add(1, std::memory_order_relaxed);
                        }
                    }
                    return true;
                };
                core::trace_segment(grid.spec, grid.dims, sensor, p.cast<double>(), visit);
            }
        });
    }
    // Every voxel a ray reached, the return's included, is visible to the LiDAR.
    constexpr std::uint8_t kSeen = LidarEvidence::kEnds | LidarEvidence::kCrossed;
    for (std::size_t v = 0; v < n; ++v)
        grid.mask_lidar[v] = (evidence.flags[v] & kSeen) != 0 ? 1 : 0;
}

void trace_cameras(std::span<const CameraRays> cameras, core::OccupancyGrid& grid) {
    const std::array<std::int64_t, 6> strides = step_strides(grid.dims);
    for (const CameraRays& camera : cameras) {
        parallel::parallel_ranges(
            camera.start.size(), 512, [&](std::size_t begin, std::size_t end) {
                for (std::size_t i = begin; i < end; ++i) {
                    if (camera.start[i] == CameraRays::kMisses) continue;
                    auto linear = static_cast<std::int64_t>(camera.start[i]);
                    auto v = static_cast<std::size_t>(linear);
                    mark(grid.mask_camera[v]);
                    for (std::uint32_t k = camera.offsets[i];
                         k < camera.offsets[i + 1] && grid.semantics[v] == core::kOccFree; ++k) {
                        linear += strides[camera.steps[k]];
                        v = static_cast<std::size_t>(linear);
                        mark(grid.mask_camera[v]);
                    }
                }
            });
    }
}

}  // namespace zopp::occupancy::detail
