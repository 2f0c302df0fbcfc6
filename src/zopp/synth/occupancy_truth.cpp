// SPDX-License-Identifier: MIT
#include "zopp/synth/occupancy_truth.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include "zopp/core/grid_trace.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::synth {
namespace {

constexpr double kSkyTraceM = 200.0;  // sky rays are traced to the grid's edge

// The voxel index range [lo, hi] along one axis that a vehicle-frame interval touches.
bool axis_range(const core::GridSpec& spec,
                std::size_t n,
                int axis,
                double lo_m,
                double hi_m,
                std::size_t& lo,
                std::size_t& hi) {
    const double a = std::floor((lo_m - spec.min_m[axis]) / spec.voxel_m);
    const double b = std::floor((hi_m - spec.min_m[axis]) / spec.voxel_m);
    if (b < 0.0 || a >= static_cast<double>(n)) return false;
    lo = static_cast<std::size_t>(std::max(a, 0.0));
    hi = static_cast<std::size_t>(std::min(b, static_cast<double>(n) - 1.0));
    return lo <= hi;
}

// Ground: every voxel whose bottom lies below the surface, with the surface's class.
void fill_ground(const World& world, const core::SE3& T_world_vehicle, core::OccupancyGrid& grid) {
    const core::GridSpec& spec = grid.spec;
    const auto& dims = grid.dims;
    for (std::size_t ix = 0; ix < dims[0]; ++ix) {
        for (std::size_t iy = 0; iy < dims[1]; ++iy) {
            const Eigen::Vector3d c = T_world_vehicle * spec.voxel_center(ix, iy, 0);
            const double height = world.street.height_m(c.x(), c.y());
            const auto cls = static_cast<std::uint8_t>(world.street.ground_class(c.x(), c.y()));
            for (std::size_t iz = 0; iz < dims[2]; ++iz) {
                const double bottom = spec.min_m.z() + static_cast<double>(iz) * spec.voxel_m;
                if (bottom >= height - T_world_vehicle.translation().z()) break;
                grid.semantics[grid.index(ix, iy, iz)] = cls;
            }
        }
    }
}

// The voxel index ranges [a, b] that a primitive's world bounds, in the vehicle frame, touch;
// false if they miss the grid.
bool voxel_range(const Primitive& p,
                 const core::SE3& T_vehicle_world,
                 const core::OccupancyGrid& grid,
                 std::array<std::size_t, 3>& a,
                 std::array<std::size_t, 3>& b) {
    const Aabb world_box = p.bounds();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
    for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d w((corner & 1) ? world_box.max.x() : world_box.min.x(),
                                (corner & 2) ? world_box.max.y() : world_box.min.y(),
                                (corner & 4) ? world_box.max.z() : world_box.min.z());
        const Eigen::Vector3d v = T_vehicle_world * w;
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    for (int axis = 0; axis < 3; ++axis) {
        const auto i = static_cast<std::size_t>(axis);
        if (!axis_range(grid.spec, grid.dims[i], axis, lo[axis], hi[axis], a[i], b[i]))
            return false;
    }
    return true;
}

// The velocity over the ground of a moving agent's primitive, vehicle frame (0 otherwise).
Eigen::Vector2d primitive_velocity(const World& world,
                                   std::size_t frame,
                                   const Primitive& p,
                                   const core::SE3& T_vehicle_world) {
    if (p.instance == 0) return Eigen::Vector2d::Zero();
    const Agent& agent = world.agents[p.instance - 1];
    if (agent.motion != core::MotionState::kDynamic) return Eigen::Vector2d::Zero();
    const Eigen::Vector2d v_world = world.velocity_world(agent, frame);
    return (T_vehicle_world.rotation() * Eigen::Vector3d(v_world.x(), v_world.y(), 0.0)).head<2>();
}

// Whether the primitive holds the voxel's centre (thin primitives: any of 3 x 3 x 3 samples).
bool holds_voxel(const Primitive& p,
                 const core::SE3& T_world_vehicle,
                 const Eigen::Vector3d& center,
                 double voxel_m,
                 bool thin) {
    const int samples = thin ? 27 : 1;
    for (int s = 0; s < samples; ++s) {
        Eigen::Vector3d q = center;
        if (thin) {
            const std::array<int, 3> k{s % 3, (s / 3) % 3, s / 9};
            for (std::size_t axis = 0; axis < 3; ++axis)
                q[static_cast<int>(axis)] += (static_cast<double>(k[axis]) - 1.0) * voxel_m / 3.0;
        }
        if (p.contains(T_world_vehicle * q)) return true;
    }
    return false;
}

void fill_solid(const World& world,
                std::size_t frame,
                const Primitive& p,
                const core::SE3& T_world_vehicle,
                const core::SE3& T_vehicle_world,
                core::OccupancyGrid& grid) {
    std::array<std::size_t, 3> a{};
    std::array<std::size_t, 3> b{};
    if (!voxel_range(p, T_vehicle_world, grid, a, b)) return;
    const core::GridSpec& spec = grid.spec;
    const bool thin = p.min_extent_m() < spec.voxel_m;
    const Eigen::Vector2d velocity = primitive_velocity(world, frame, p, T_vehicle_world);
    const auto cls = static_cast<std::uint8_t>(p.class_id);
    for (std::size_t ix = a[0]; ix <= b[0]; ++ix) {
        for (std::size_t iy = a[1]; iy <= b[1]; ++iy) {
            for (std::size_t iz = a[2]; iz <= b[2]; ++iz) {
                if (!holds_voxel(p, T_world_vehicle, spec.voxel_center(ix, iy, iz), spec.voxel_m,
                                 thin))
                    continue;
                const std::size_t index = grid.index(ix, iy, iz);
                grid.semantics[index] = cls;
                grid.flow[2 * index] = static_cast<float>(velocity.x());
                grid.flow[2 * index + 1] = static_cast<float>(velocity.y());
            }
        }
    }
}

struct Segment {
    Eigen::Vector3d from;
    Eigen::Vector3d to;
};

// Camera rays through every stride-th pixel, up to the surface the pixel sees (or far, for the
// sky).
std::vector<Segment> camera_segments(const World& world,
                                     const std::vector<CameraView>& views,
                                     const std::vector<std::vector<Eigen::Vector3f>>& rays) {
    std::vector<Segment> out;
    const auto stride = static_cast<std::size_t>(world.scenario.occupancy.camera_ray_stride_px);
    for (std::size_t c = 0; c < views.size(); ++c) {
        const core::CameraSensor& sensor = world.sensors.cameras[c];
        const Eigen::Vector3d origin = sensor.T_vehicle_camera.translation();
        const Eigen::Matrix3d& R = sensor.T_vehicle_camera.rotation();
        const auto w = static_cast<std::size_t>(sensor.model.width_px());
        const auto h = static_cast<std::size_t>(sensor.model.height_px());
        for (std::size_t v = stride / 2; v < h; v += stride) {
            for (std::size_t u = stride / 2; u < w; u += stride) {
                const std::size_t i = v * w + u;
                const float range = views[c].range_m[i];
                const double length =
                    std::isfinite(range) ? static_cast<double>(range) : kSkyTraceM;
                out.push_back({origin, origin + R * (length * rays[c][i].cast<double>())});
            }
        }
    }
    return out;
}

// Marks every voxel the segments cross, in parallel chunks. Several threads may mark the same
// voxel: the stores are atomic (relaxed: every writer writes 1), so the result is the same
// whatever the scheduling.
void trace_all(const std::vector<Segment>& segments,
               core::OccupancyGrid& grid,
               std::vector<std::uint8_t>& mask) {
    constexpr std::size_t kChunks = 16;
    parallel::parallel_for_all(kChunks, [&](std::size_t chunk) {
        const std::size_t begin = segments.size() * chunk / kChunks;
        const std::size_t end = segments.size() * (chunk + 1) / kChunks;
        for (std::size_t i = begin; i < end; ++i) {
            core::trace_segment(
                grid.spec, grid.dims, segments[i].from, segments[i].to,
                [&](std::size_t index, bool /*last*/) {
                    std::atomic_ref<std::uint8_t>(mask[index]).store(1, std::memory_order_relaxed);
                    return true;
                });
        }
    });
}

}  // namespace

core::OccupancyGrid occupancy_truth(const Scene& scene,
                                    const LidarSweep& sweep,
                                    const std::vector<CameraView>& views,
                                    const std::vector<std::vector<Eigen::Vector3f>>& rays) {
    const World& world = scene.world();
    const std::size_t frame = scene.frame();
    core::OccupancyGrid grid =
        core::OccupancyGrid::empty(core::grid_spec_of(world.scenario.occupancy));
    const core::SE3& T_world_vehicle = world.ego_poses[frame].T_world_vehicle;
    const core::SE3 T_vehicle_world = T_world_vehicle.inverse();
    fill_ground(world, T_world_vehicle, grid);
    // Solids: stuff first, then things (which win where they share a voxel).
    for (const bool things : {false, true}) {
        for (const Primitive& p : scene.primitives())
            if ((p.instance != 0) == things)
                fill_solid(world, frame, p, T_world_vehicle, T_vehicle_world, grid);
    }
    // Visibility: voxels crossed by LiDAR rays up to their returns, and by camera rays up to the
    // first surface.
    std::vector<Segment> lidar_rays;
    lidar_rays.reserve(sweep.cloud.size());
    const Eigen::Vector3d lidar = world.sensors.lidars.front().T_vehicle_lidar.translation();
    for (const core::PointXYZI& point : sweep.cloud.points)
        lidar_rays.push_back({lidar, Eigen::Vector3d(point.x, point.y, point.z)});
    trace_all(lidar_rays, grid, grid.mask_lidar);
    trace_all(camera_segments(world, views, rays), grid, grid.mask_camera);
    return grid;
}

}  // namespace zopp::synth
