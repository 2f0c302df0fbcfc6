// SPDX-License-Identifier: MIT
#include "zopp/occupancy/rays.hpp"

#include <atomic>

#include "zopp/core/grid_trace.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

CameraRays rays_of(const core::CameraSensor& camera, int stride_px, int max_rays) {
    CameraRays rays;
    rays.origin = camera.T_vehicle_camera.translation();
    const int w = camera.model.width_px();
    const int h = camera.model.height_px();
    int stride = stride_px;
    while (static_cast<long>(w / stride) * static_cast<long>(h / stride) > max_rays)
        ++stride;
    for (int v = stride / 2; v < h; v += stride) {
        for (int u = stride / 2; u < w; u += stride) {
            const Eigen::Vector3d d = camera.model.unproject(
                Eigen::Vector2d(static_cast<double>(u), static_cast<double>(v)), 1.0);
            rays.directions.push_back((camera.T_vehicle_camera.rotation() * d).normalized());
        }
    }
    return rays;
}

}  // namespace

std::vector<CameraRays> camera_rays(std::span<const core::CameraSensor> cameras,
                                    int stride_px,
                                    int max_rays) {
    std::vector<CameraRays> out;
    for (const core::CameraSensor& camera : cameras)
        out.push_back(rays_of(camera, stride_px, max_rays));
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
                 bool carving,
                 float carve_radius_m,
                 core::OccupancyGrid& grid,
                 LidarEvidence& evidence) {
    const std::size_t n = grid.num_voxels();
    reset_evidence(surfaces, n, evidence);
    const float r2 = carve_radius_m * carve_radius_m;
    const std::uint8_t carve_bit = carving ? LidarEvidence::kStaticSurface : 0;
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
                    if (!last && (seen & carve_bit) != 0) {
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
    const core::GridSpec& spec = grid.spec;
    const double reach_m = (spec.max_m - spec.min_m).norm() * 2.0;
    for (const CameraRays& camera : cameras) {
        parallel::parallel_ranges(
            camera.directions.size(), 512, [&](std::size_t begin, std::size_t end) {
                for (std::size_t i = begin; i < end; ++i) {
                    core::trace_segment(spec, grid.dims, camera.origin,
                                        camera.origin + reach_m * camera.directions[i],
                                        [&](std::size_t v, bool) {
                                            mark(grid.mask_camera[v]);
                                            return grid.semantics[v] == core::kOccFree;
                                        });
                }
            });
    }
}

}  // namespace zopp::occupancy::detail
