// SPDX-License-Identifier: MIT
#include "zopp/core/se3.hpp"

#include <cmath>

#include "zopp/core/angle.hpp"

namespace zopp::core {

SE3 SE3::from_matrix(const Eigen::Matrix4d& matrix) {
    return {matrix.topLeftCorner<3, 3>(), matrix.topRightCorner<3, 1>()};
}

SE3 SE3::from_yaw(double yaw_rad, const Eigen::Vector3d& translation) {
    return {Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(), translation};
}

Eigen::Matrix4d SE3::matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation_;
    m.topRightCorner<3, 1>() = translation_;
    return m;
}

double SE3::yaw_rad() const {
    return wrap_angle_rad(std::atan2(rotation_(1, 0), rotation_(0, 0)));
}

SE3 SE3::inverse() const {
    const Eigen::Matrix3d rotation_t = rotation_.transpose();
    return {rotation_t, -(rotation_t * translation_)};
}

bool SE3::is_approx(const SE3& other, double tolerance) const {
    return (rotation_ - other.rotation_).cwiseAbs().maxCoeff() <= tolerance &&
           (translation_ - other.translation_).cwiseAbs().maxCoeff() <= tolerance;
}

RigidCheck check_rigid(const Eigen::Matrix4d& matrix, double tolerance) {
    RigidCheck check;
    check.finite = matrix.allFinite();
    if (!check.finite) return check;
    const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
    check.orthogonality_error =
        (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    check.determinant = rotation.determinant();
    check.bottom_row_error =
        (matrix.row(3) - Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)).cwiseAbs().maxCoeff();
    check.ok = check.orthogonality_error <= tolerance &&
               std::abs(check.determinant - 1.0) <= tolerance &&
               check.bottom_row_error <= tolerance;
    return check;
}

}  // namespace zopp::core
