// SPDX-License-Identifier: MIT
#include "zopp/core/box.hpp"

#include <cmath>

#include "zopp/core/angle.hpp"

namespace zopp::core {

std::array<Eigen::Vector3d, 8> box_corners(const Box3& box) {
    const SE3 T_parent_box = box.pose();
    const Eigen::Vector3d half = 0.5 * box.size;
    // Counter-clockwise from above, starting front-left.
    constexpr std::array<std::array<double, 2>, 4> kSigns{{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}};
    std::array<Eigen::Vector3d, 8> corners;
    for (std::size_t face = 0; face < 2; ++face) {
        const double z = face == 0 ? -half.z() : half.z();
        for (std::size_t i = 0; i < 4; ++i) {
            const Eigen::Vector3d p_box(kSigns[i][0] * half.x(), kSigns[i][1] * half.y(), z);
            corners[face * 4 + i] = T_parent_box * p_box;
        }
    }
    return corners;
}

PointInBox::PointInBox(const Box3& box, double margin_m)
    : center_(box.center),
      half_(0.5 * box.size + Eigen::Vector3d::Constant(margin_m)),
      cos_(std::cos(box.heading_rad)),
      sin_(std::sin(box.heading_rad)) {}

Box3 transform_box(const SE3& T_to_from, const Box3& box) {
    Box3 out = box;
    out.center = T_to_from * box.center;
    const Eigen::Vector3d heading_from(std::cos(box.heading_rad), std::sin(box.heading_rad), 0.0);
    const Eigen::Vector3d heading_to = T_to_from.rotation() * heading_from;
    out.heading_rad = wrap_angle_rad(std::atan2(heading_to.y(), heading_to.x()));
    return out;
}

}  // namespace zopp::core
