// SPDX-License-Identifier: MIT
// Decode steps 7-10: what the LiDAR cannot see but the truth counts as occupied. Vehicles are
// solid, facades rise above the beams, the ground has no gaps, and everything below a ground
// surface is ground.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include "zopp/core/box.hpp"
#include "zopp/occupancy/decode.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

// The voxel index ranges [a, b] per axis that the box's axis-aligned bounds touch; false if the
// box misses the grid.
bool box_voxel_range(const core::Box3& box,
                     const core::OccupancyGrid& grid,
                     std::array<std::size_t, 3>& a,
                     std::array<std::size_t, 3>& b) {
    const core::GridSpec& spec = grid.spec;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
    for (const Eigen::Vector3d& corner : core::box_corners(box)) {
        lo = lo.cwiseMin(corner);
        hi = hi.cwiseMax(corner);
    }
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const auto i = static_cast<int>(axis);
        const double first = std::floor((lo[i] - spec.min_m[i]) / spec.voxel_m);
        const double last = std::floor((hi[i] - spec.min_m[i]) / spec.voxel_m);
        const auto count = static_cast<double>(grid.dims[axis]);
        if (last < 0.0 || first >= count) return false;
        a[axis] = static_cast<std::size_t>(std::max(first, 0.0));
        b[axis] = static_cast<std::size_t>(std::min(last, count - 1.0));
    }
    return true;
}

void fill_box(const FillBox& fill,
              double shrink_m,
              const FrameBoxes& boxes,
              const Workspace& work,
              core::OccupancyGrid& grid) {
    std::array<std::size_t, 3> a{};
    std::array<std::size_t, 3> b{};
    if (!box_voxel_range(fill.box, grid, a, b)) return;
    const core::PointInBox inside(fill.box, -shrink_m);
    for (std::size_t ix = a[0]; ix <= b[0]; ++ix) {
        for (std::size_t iy = a[1]; iy <= b[1]; ++iy) {
            for (std::size_t iz = a[2]; iz <= b[2]; ++iz) {
                const std::size_t v = grid.index(ix, iy, iz);
                if (work.head[v] >= 0 || work.lidar.crossed(v) ||
                    grid.semantics[v] != core::kOccFree)
                    continue;
                if (!inside(grid.spec.voxel_center(ix, iy, iz))) continue;
                grid.semantics[v] = fill.cls;
                if (fill.moving_box >= 0)
                    set_flow(grid, v, boxes.flow[static_cast<std::size_t>(fill.moving_box)]);
            }
        }
    }
}

// Per column: the top ground layer + 1 (0 = no ground) and its class, and whether the column
// is empty.
struct GroundLayers {
    std::vector<std::uint8_t> layer;
    std::vector<std::uint8_t> cls;
    std::vector<std::uint8_t> empty;
};

GroundLayers ground_layers(const std::vector<std::uint8_t>& ground,
                           const core::OccupancyGrid& grid) {
    const std::size_t columns = grid.dims[0] * grid.dims[1];
    const std::size_t nz = grid.dims[2];
    GroundLayers g{std::vector<std::uint8_t>(columns, 0), std::vector<std::uint8_t>(columns, 0),
                   std::vector<std::uint8_t>(columns, 0)};
    for (std::size_t column = 0; column < columns; ++column) {
        bool nothing = true;
        for (std::size_t z = nz; z-- > 0;) {
            const std::size_t v = column * nz + z;
            if (grid.semantics[v] != core::kOccFree) nothing = false;
            if (ground[v] && g.layer[column] == 0) {
                g.layer[column] = static_cast<std::uint8_t>(std::min<std::size_t>(z + 1, 255));
                g.cls[column] = grid.semantics[v];
            }
        }
        g.empty[column] = nothing ? 1 : 0;
    }
    return g;
}

// An empty column without ground next to at least 3 with ground takes their majority class
// and lowest layer (into next); false if it does not.
bool grow_column(std::size_t ix,
                 std::size_t iy,
                 std::size_t nx,
                 std::size_t ny,
                 const GroundLayers& g,
                 GroundLayers& next) {
    const std::size_t column = ix * ny + iy;
    if (!g.empty[column] || g.layer[column] != 0) return false;
    std::array<std::uint8_t, kClasses> count{};
    std::uint8_t lowest = 255;
    int neighbours = 0;
    for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
            const auto jx = static_cast<std::int64_t>(ix) + dx;
            const auto jy = static_cast<std::int64_t>(iy) + dy;
            if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= static_cast<std::int64_t>(nx) ||
                jy >= static_cast<std::int64_t>(ny))
                continue;
            const std::size_t j = static_cast<std::size_t>(jx) * ny + static_cast<std::size_t>(jy);
            if (g.layer[j] == 0) continue;
            ++neighbours;
            if (g.cls[j] < kClasses) ++count[g.cls[j]];
            lowest = std::min(lowest, g.layer[j]);
        }
    }
    if (neighbours < 3) return false;
    std::size_t best = 0;
    for (std::size_t k = 1; k < kClasses; ++k)
        if (count[k] > count[best]) best = k;
    next.layer[column] = lowest;
    next.cls[column] = static_cast<std::uint8_t>(best);
    return true;
}

// One growth step over every column; false if nothing grew.
bool grow_ground(const core::OccupancyGrid& grid, GroundLayers& g, GroundLayers& next) {
    const std::size_t nx = grid.dims[0];
    const std::size_t ny = grid.dims[1];
    std::atomic<bool> changed{false};
    parallel::parallel_ranges(nx, 8, [&](std::size_t x_begin, std::size_t x_end) {
        for (std::size_t ix = x_begin; ix < x_end; ++ix)
            for (std::size_t iy = 0; iy < ny; ++iy)
                if (grow_column(ix, iy, nx, ny, g, next))
                    changed.store(true, std::memory_order_relaxed);
    });
    g.layer = next.layer;
    g.cls = next.cls;
    return changed;
}

}  // namespace

void fill_vehicle_boxes(const std::vector<FillBox>& fills,
                        double shrink_m,
                        const FrameBoxes& boxes,
                        const Workspace& work,
                        core::OccupancyGrid& grid) {
    // The inside of a vehicle's box that no surface claims and no ray of this frame crossed is
    // the vehicle (the LiDAR sees one side; the cameras, lower, see parts of the body the LiDAR
    // never hit).
    if (shrink_m < 0.0) return;
    for (const FillBox& fill : fills)
        fill_box(fill, shrink_m, boxes, work, grid);
}

void extend_buildings(const LidarEvidence& lidar, core::OccupancyGrid& grid) {
    // Above a facade, space no ray of this frame crossed is building too (the LiDAR's beams
    // reach only a few metres up; facades rise above the grid).
    const auto building = static_cast<std::uint8_t>(core::ClassId::kBuilding);
    const std::size_t nz = grid.dims[2];
    parallel::parallel_ranges(
        grid.dims[0] * grid.dims[1], 256, [&](std::size_t begin, std::size_t end) {
            for (std::size_t column = begin; column < end; ++column) {
                bool below_is_building = false;
                for (std::size_t v = column * nz; v < (column + 1) * nz; ++v) {
                    if (grid.semantics[v] == building) {
                        below_is_building = true;
                    } else if (grid.semantics[v] != core::kOccFree || lidar.crossed(v) ||
                               lidar.ends(v)) {
                        below_is_building = false;
                    } else if (below_is_building) {
                        grid.semantics[v] = building;
                    }
                }
            }
        });
}

void fill_ground_gaps(int steps, std::vector<std::uint8_t>& ground, core::OccupancyGrid& grid) {
    // The LiDAR's rings are over a metre apart at 25 m: a column with nothing in it takes the
    // ground of its neighbours, grown `steps` voxels out from observed ground.
    if (steps <= 0) return;
    GroundLayers g = ground_layers(ground, grid);
    GroundLayers next{g.layer, g.cls, {}};
    for (int step = 0; step < steps; ++step)
        if (!grow_ground(grid, g, next)) break;
    const std::size_t nz = grid.dims[2];
    for (std::size_t column = 0; column < g.layer.size(); ++column) {
        if (!g.empty[column] || g.layer[column] == 0) continue;
        const std::size_t top = std::min<std::size_t>(g.layer[column], nz);
        ground[column * nz + top - 1] = 1;
        grid.semantics[column * nz + top - 1] = g.cls[column];
    }
}

void fill_below_ground(const std::vector<std::uint8_t>& ground, core::OccupancyGrid& grid) {
    // The truth's rule: a voxel whose bottom lies below the surface is ground.
    const std::size_t nz = grid.dims[2];
    parallel::parallel_ranges(
        grid.dims[0] * grid.dims[1], 256, [&](std::size_t begin, std::size_t end) {
            for (std::size_t column = begin; column < end; ++column) {
                std::uint8_t cls = core::kOccFree;
                for (std::size_t z = nz; z-- > 0;) {
                    const std::size_t v = column * nz + z;
                    if (ground[v]) {
                        cls = grid.semantics[v];
                    } else if (cls != core::kOccFree && grid.semantics[v] == core::kOccFree) {
                        grid.semantics[v] = cls;
                    }
                }
            }
        });
}

}  // namespace zopp::occupancy::detail
