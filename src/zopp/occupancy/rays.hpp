// SPDX-License-Identifier: MIT
// Ray casting and visibility (Occ3D's masks, paper 3.4): the frame's LiDAR rays mark the voxels
// they cross (visible to the LiDAR) and carry free-space evidence against the fused static
// surfaces; camera rays mark every voxel up to the first occupied one.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/sequence.hpp"

namespace zopp::occupancy::detail {

/// Sets a flag that several threads may set: a relaxed atomic store (every writer writes 1), so
/// the result does not depend on the scheduling. Storing only when the flag is not yet set keeps
/// the threads from bouncing the cache lines of the voxels every ray starts in.
inline void mark(std::uint8_t& flag) {
    std::atomic_ref<std::uint8_t> ref(flag);
    if (ref.load(std::memory_order_relaxed) == 0) ref.store(1, std::memory_order_relaxed);
}

/// One camera's rays: every stride-th pixel centre (the truth's sampling), unprojected once. The
/// grid is fixed in the vehicle frame and so is each ray, so each ray's walk through the grid
/// (trace_segment's voxels, in order) is the same in every frame: it is traced once and kept
/// as a start voxel and one step code (a byte) per further voxel.
struct CameraRays {
    static constexpr std::uint32_t kMisses = ~std::uint32_t{0};  ///< the ray misses the grid
    std::vector<std::uint32_t> start;    ///< per ray: its first voxel, or kMisses
    std::vector<std::uint32_t> offsets;  ///< per ray, into steps; one more at the end
    std::vector<std::uint8_t> steps;     ///< index into the grid's step strides (6 codes)
};

/// The rays of every camera; the stride grows until a camera has at most max_rays.
[[nodiscard]] std::vector<CameraRays> camera_rays(std::span<const core::CameraSensor> cameras,
                                                  int stride_px,
                                                  int max_rays,
                                                  const core::GridSpec& spec);

/// Per voxel, what this frame's LiDAR rays say (sized to the grid by trace_lidar). The flags of
/// a voxel share one byte, so that a ray's step reads and writes one byte.
struct LidarEvidence {
    static constexpr std::uint8_t kEnds = 1;           ///< a ray ended here
    static constexpr std::uint8_t kCrossed = 2;        ///< a ray crossed it without ending
    static constexpr std::uint8_t kStaticSurface = 4;  ///< it holds a static surface (input)
    std::vector<std::uint8_t> flags;
    std::vector<std::uint32_t> passes;  ///< rays that passed the voxel's static surface (capped)

    [[nodiscard]] bool ends(std::size_t v) const { return (flags[v] & kEnds) != 0; }
    [[nodiscard]] bool crossed(std::size_t v) const { return (flags[v] & kCrossed) != 0; }
};

/// The fused static surface per voxel (for carving): the hit-weighted mean of its static
/// surfels, vehicle frame.
struct StaticSurfaces {
    std::vector<Eigen::Vector3f> mean;
    std::vector<std::uint8_t> present;
};

/// Traces every LiDAR return from its sensor: sets grid.mask_lidar on every voxel from the
/// sensor to the return (the return's included), and the evidence. A ray that passes a voxel's
/// static surface within carve_radius_m, and goes on, counts a pass, up to carve_min_passes or a
/// few more (0: carving off, no passes).
void trace_lidar(std::span<const core::LidarSensor> lidars,
                 std::span<const core::PointCloud> clouds,
                 const StaticSurfaces& surfaces,
                 std::uint32_t carve_min_passes,
                 float carve_radius_m,
                 core::OccupancyGrid& grid,
                 LidarEvidence& evidence);

/// Sets grid.mask_camera on every voxel a camera ray crosses up to the first occupied one (that
/// one included), or to the grid's edge.
void trace_cameras(std::span<const CameraRays> cameras, core::OccupancyGrid& grid);

}  // namespace zopp::occupancy::detail
