// SPDX-License-Identifier: MIT
// The solids the world is made of: upright (yaw-only) boxes, ellipsoids and vertical frusta
// (cylinders and cones). Each carries its class, its instance and a material, so a ray hit gives
// every ground-truth label at once.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "zopp/core/taxonomy.hpp"

namespace zopp::synth {

enum class Shape : std::uint8_t {
    kBox,        ///< half = half extents along the yawed x, y and z
    kEllipsoid,  ///< half = radii along the yawed x, y and z
    kFrustum,    ///< a vertical truncated cone; center = base centre, half = (r_bottom, r_top, h)
};

/// Surface patterns of the camera rendering (the LiDAR sees only reflectance).
enum class Pattern : std::uint8_t { kPlain, kWindows, kLeaves, kBark, kStripes, kLamp };

struct Material {
    std::array<float, 3> albedo{0.5F, 0.5F, 0.5F};  ///< linear RGB in [0, 1]
    float reflectance = 0.3F;                       ///< LiDAR reflectance in [0, 1]
    Pattern pattern = Pattern::kPlain;
};

/// An axis-aligned bounding box.
struct Aabb {
    Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
    Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);

    void grow(const Aabb& other) {
        min = min.cwiseMin(other.min);
        max = max.cwiseMax(other.max);
    }
    [[nodiscard]] Eigen::Vector3d center() const { return 0.5 * (min + max); }
};

/// A solid in the world frame.
struct Primitive {
    Shape shape = Shape::kBox;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    Eigen::Vector3d half = Eigen::Vector3d::Ones();
    double cos_yaw = 1.0;
    double sin_yaw = 0.0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    std::uint32_t instance = 0;  ///< the track id of a thing, 0 for stuff
    Material material;

    /// Sets the yaw (counter-clockwise about +z).
    void set_yaw(double yaw_rad);
    [[nodiscard]] Aabb bounds() const;
    /// True if point lies inside the solid (or on its surface).
    [[nodiscard]] bool contains(const Eigen::Vector3d& point) const;
    /// The smallest extent of the solid, to decide how finely to sample it on a voxel grid.
    [[nodiscard]] double min_extent_m() const;
};

struct Ray {
    Eigen::Vector3d origin;
    Eigen::Vector3d direction;  ///< unit length
};

/// Where a ray enters a primitive: distance along the ray and the outward surface normal.
struct SurfaceHit {
    double t = 0.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

/// The first entry of the ray into the primitive with t in (t_min, t_max), if any. A ray that
/// starts inside a solid sees it only from inside: its exit is not reported (sensors never sit
/// inside objects: the world generator keeps them clear).
[[nodiscard]] std::optional<SurfaceHit> intersect(const Primitive& primitive,
                                                  const Ray& ray,
                                                  double t_min,
                                                  double t_max);

}  // namespace zopp::synth
