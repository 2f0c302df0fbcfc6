// SPDX-License-Identifier: MIT
// 7-DoF upright boxes (docs/conventions.md): centre at the geometric centre, size = (length along
// the heading, width, height), heading = yaw counter-clockwise from +x, in (-pi, pi].
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "zopp/core/se3.hpp"

namespace zopp::core {

struct Box3 {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< length, width, height (m)
    double heading_rad = 0.0;

    /// The box's own frame in its parent frame: x along the heading, origin at the centre.
    [[nodiscard]] SE3 pose() const { return SE3::from_yaw(heading_rad, center); }
};

/// The 8 corners: bottom face first (z = centre - h/2), counter-clockwise seen from above,
/// starting at the front-left corner (+l/2, +w/2), then the top face in the same order.
[[nodiscard]] std::array<Eigen::Vector3d, 8> box_corners(const Box3& box);

/// Point-in-box for many points against one box: the heading's sine and cosine are computed
/// once, so a test is six multiply-adds and three compares.
class PointInBox {
  public:
    /// margin_m grows the box on every side (negative shrinks it).
    explicit PointInBox(const Box3& box, double margin_m = 0.0);
    /// True if point lies inside the box or on its boundary.
    [[nodiscard]] bool operator()(const Eigen::Vector3d& point) const {
        const Eigen::Vector3d offset = point - center_;
        // Rotate the offset into the box frame by -heading.
        const double along = cos_ * offset.x() + sin_ * offset.y();
        const double across = -sin_ * offset.x() + cos_ * offset.y();
        return std::abs(along) <= half_.x() && std::abs(across) <= half_.y() &&
               std::abs(offset.z()) <= half_.z();
    }

  private:
    Eigen::Vector3d center_;
    Eigen::Vector3d half_;  ///< half extents plus margin
    double cos_;
    double sin_;
};

/// True if point lies inside the box or on its boundary (within margin_m, which may be negative
/// to shrink the box). For many points, build one PointInBox instead.
[[nodiscard]] inline bool box_contains(const Box3& box,
                                       const Eigen::Vector3d& point,
                                       double margin_m = 0.0) {
    return PointInBox(box, margin_m)(point);
}

/// The box re-expressed in another frame: T_to_from maps the box's current frame into the target
/// frame. The box stays upright, with the heading of its rotated x axis (exact when T_to_from
/// rotates about z only, as between the vehicle frames of a flat road).
[[nodiscard]] Box3 transform_box(const SE3& T_to_from, const Box3& box);

/// Volume in cubic metres.
[[nodiscard]] inline double box_volume_m3(const Box3& box) {
    return box.size.x() * box.size.y() * box.size.z();
}

}  // namespace zopp::core
