// SPDX-License-Identifier: MIT
// The stage's settings and class rules.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "zopp/occupancy/occupancy.hpp"

namespace zopp::occupancy {

using core::ClassId;

bool is_ground_class(ClassId id) {
    switch (id) {
        case ClassId::kCurb:
        case ClassId::kRoad:
        case ClassId::kLaneMarker:
        case ClassId::kOtherGround:
        case ClassId::kWalkable:
        case ClassId::kSidewalk:
            return true;
        default:
            return false;
    }
}

bool is_thin_class(ClassId id) {
    switch (id) {
        case ClassId::kPole:
        case ClassId::kSign:
        case ClassId::kTrafficLight:
        case ClassId::kConstructionCone:
        case ClassId::kBarrier:
        case ClassId::kBicycle:
        case ClassId::kMotorcycle:
        case ClassId::kPedestrian:
        case ClassId::kBicyclist:
        case ClassId::kMotorcyclist:
        case ClassId::kTreeTrunk:
            return true;
        default:
            return false;
    }
}

double decode_memory_bytes(const core::GridSpec& spec) {
    const std::array<std::size_t, 3> n = spec.dims();
    const double voxels =
        static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]);
    // The grid (semantics, two masks, two flow floats) plus the decoder's arrays (candidate
    // head, carving counts, ray ends, fill marks, means) and the npz encoder's copy.
    constexpr double kGridBytes = 3.0 + 8.0;
    constexpr double kWorkBytes = 4.0 + 4.0 + 1.0 + 4.0 + 1.0 + 12.0 + 1.0;
    return voxels * (2.0 * kGridBytes + kWorkBytes);
}

void validate(const OccupancyConfig& c) {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw std::invalid_argument(what);
    };
    require(std::isfinite(c.voxel_m) && c.voxel_m > 0.0, "voxel_m: must be positive");
    require(std::isfinite(c.world_voxel_m) && c.world_voxel_m > 0.0,
            "world_voxel_m: must be positive");
    const std::array<std::pair<double, double>, 3> extent{
        {{c.min_x_m, c.max_x_m}, {c.min_y_m, c.max_y_m}, {c.min_z_m, c.max_z_m}}};
    const std::array<const char*, 3> names{"x", "y", "z"};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        require(std::isfinite(extent[axis].first) && std::isfinite(extent[axis].second) &&
                    extent[axis].second - extent[axis].first >= c.voxel_m,
                std::string("min_") + names[axis] + "_m, max_" + names[axis] +
                    "_m: the extent must hold at least one voxel");
    }
    require(c.min_hits >= 1, "min_hits: must be at least 1");
    require(c.min_class_votes >= 1, "min_class_votes: must be at least 1");
    require(c.box_margin_m >= 0.0 && c.ground_clearance_m >= 0.0,
            "box_margin_m, ground_clearance_m: must not be negative");
    require(c.carve_min_passes >= 0, "carve_min_passes: must not be negative");
    require(c.camera_ray_stride_px >= 1, "camera_ray_stride_px: must be at least 1");
    require(c.max_camera_rays >= 1, "max_camera_rays: must be at least 1");
    const core::GridSpec spec = core::grid_spec_of(c);
    const std::array<std::size_t, 3> n = spec.dims();
    const double voxels =
        static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]);
    const double mb = decode_memory_bytes(spec) / (1024.0 * 1024.0);
    if (mb > c.max_memory_mb) {
        throw std::invalid_argument("max_memory_mb: the grid of " + std::to_string(n[0]) + " x " +
                                    std::to_string(n[1]) + " x " + std::to_string(n[2]) +
                                    " voxels needs about " + std::to_string(static_cast<long>(mb)) +
                                    " MB per frame, over the limit of " +
                                    std::to_string(static_cast<long>(c.max_memory_mb)) +
                                    " MB: use a larger voxel_m or a smaller extent");
    }
    // Linear voxel indices are 32-bit in the decoder.
    require(voxels < 4.0e9, "voxel_m: the grid has more than 2^32 voxels");
}

void DecodeProfile::add(std::string_view step, double s) {
    for (auto& [name, total] : seconds) {
        if (name == step) {
            total += s;
            return;
        }
    }
    seconds.emplace_back(std::string(step), s);
}

}  // namespace zopp::occupancy
