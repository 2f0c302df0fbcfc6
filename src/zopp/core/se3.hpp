// SPDX-License-Identifier: MIT
// Rigid transforms. Names carry frames: T_a_b maps coordinates in frame b into frame a, so
// T_world_vehicle * T_vehicle_lidar = T_world_lidar, and p_world = T_world_vehicle * p_vehicle.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace zopp::core {

/// A rigid transform (rotation + translation) in SE(3).
class SE3 {
  public:
    /// The identity.
    SE3() : rotation_(Eigen::Matrix3d::Identity()), translation_(Eigen::Vector3d::Zero()) {}

    /// From a rotation and a translation. The rotation is trusted: check untrusted input with
    /// check_rigid() first (io does so for every matrix it reads).
    SE3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
        : rotation_(rotation), translation_(translation) {}

    /// From a 4x4 homogeneous matrix whose top-left block is a rotation (see check_rigid()).
    [[nodiscard]] static SE3 from_matrix(const Eigen::Matrix4d& matrix);

    /// A rotation of yaw_rad about +z followed by a translation: the pose of an upright object.
    [[nodiscard]] static SE3 from_yaw(double yaw_rad, const Eigen::Vector3d& translation);

    [[nodiscard]] const Eigen::Matrix3d& rotation() const { return rotation_; }
    [[nodiscard]] const Eigen::Vector3d& translation() const { return translation_; }
    [[nodiscard]] Eigen::Matrix4d matrix() const;

    /// Yaw of the rotated +x axis about +z, in (-pi, pi]. Exact for upright poses, and the
    /// heading of the projected x axis otherwise.
    [[nodiscard]] double yaw_rad() const;

    [[nodiscard]] SE3 inverse() const;

    /// Composition: (T_a_b * T_b_c) = T_a_c.
    [[nodiscard]] SE3 operator*(const SE3& other) const {
        return {rotation_ * other.rotation_, rotation_ * other.translation_ + translation_};
    }

    /// Applies the transform to a point.
    [[nodiscard]] Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
        return rotation_ * point + translation_;
    }

    /// Applies the transform to a single-precision point (the LiDAR storage type), computing in
    /// double so that world coordinates far from the origin keep millimetre precision.
    [[nodiscard]] Eigen::Vector3d operator*(const Eigen::Vector3f& point) const {
        return rotation_ * point.cast<double>() + translation_;
    }

    [[nodiscard]] bool is_approx(const SE3& other, double tolerance = 1e-9) const;

  private:
    Eigen::Matrix3d rotation_;
    Eigen::Vector3d translation_;
};

/// How far a 4x4 matrix is from a rigid transform.
struct RigidCheck {
    bool ok = false;
    double orthogonality_error = 0.0;  ///< max |R^T R - I| entry
    double determinant = 0.0;          ///< det(R); +1 for a rotation, -1 for a reflection
    double bottom_row_error = 0.0;     ///< max |row 3 - (0, 0, 0, 1)| entry
    bool finite = true;                ///< every entry is finite
};

/// Checks that matrix is a rigid transform within tolerance (default 1e-6: float round-off
/// from datasets passes, a scaled or sheared matrix does not).
[[nodiscard]] RigidCheck check_rigid(const Eigen::Matrix4d& matrix, double tolerance = 1e-6);

}  // namespace zopp::core
