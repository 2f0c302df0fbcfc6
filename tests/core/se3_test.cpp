// SPDX-License-Identifier: MIT
#include "zopp/core/se3.hpp"

#include <numbers>

#include <gtest/gtest.h>

namespace zopp::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SE3, YawRotatesXIntoY) {
    const SE3 T_world_vehicle = SE3::from_yaw(kPi / 2, {10.0, 0.0, 0.0});
    const Eigen::Vector3d p_world = T_world_vehicle * Eigen::Vector3d(1.0, 0.0, 0.0);
    EXPECT_NEAR(p_world.x(), 10.0, 1e-12);
    EXPECT_NEAR(p_world.y(), 1.0, 1e-12);
    EXPECT_NEAR(p_world.z(), 0.0, 1e-12);
    EXPECT_NEAR(T_world_vehicle.yaw_rad(), kPi / 2, 1e-12);
}

TEST(SE3, CompositionChainsFrames) {
    // T_world_vehicle * T_vehicle_lidar = T_world_lidar: a point 1 m ahead of a LiDAR mounted 2 m
    // up, on a vehicle at (5, 5) facing -y, lands 1 m towards -y from (5, 5, 2).
    const SE3 T_world_vehicle = SE3::from_yaw(-kPi / 2, {5.0, 5.0, 0.0});
    const SE3 T_vehicle_lidar = SE3::from_yaw(0.0, {0.0, 0.0, 2.0});
    const SE3 T_world_lidar = T_world_vehicle * T_vehicle_lidar;
    const Eigen::Vector3d p = T_world_lidar * Eigen::Vector3d(1.0, 0.0, 0.0);
    EXPECT_NEAR(p.x(), 5.0, 1e-12);
    EXPECT_NEAR(p.y(), 4.0, 1e-12);
    EXPECT_NEAR(p.z(), 2.0, 1e-12);
    // Associativity against applying one transform after the other.
    const Eigen::Vector3d q(0.3, -2.0, 7.0);
    EXPECT_TRUE((T_world_lidar * q).isApprox(T_world_vehicle * (T_vehicle_lidar * q), 1e-12));
}

TEST(SE3, InverseUndoes) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const SE3 T(R, {1.0, -2.0, 3.0});
    EXPECT_TRUE((T * T.inverse()).is_approx(SE3(), 1e-12));
    EXPECT_TRUE((T.inverse() * T).is_approx(SE3(), 1e-12));
    const Eigen::Vector3d p(4.0, 5.0, 6.0);
    EXPECT_TRUE((T.inverse() * (T * p)).isApprox(p, 1e-12));
}

TEST(SE3, MatrixRoundTrip) {
    const SE3 T = SE3::from_yaw(0.7, {1.0, 2.0, 3.0});
    EXPECT_TRUE(SE3::from_matrix(T.matrix()).is_approx(T, 0.0));
    EXPECT_EQ(T.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(SE3, FloatPointsComputeInDouble) {
    // Far from the origin, float translation would lose centimetres; points go through double.
    const SE3 T_world_vehicle = SE3::from_yaw(0.0, {4'000'000.123, 0.0, 0.0});
    const Eigen::Vector3d p = T_world_vehicle * Eigen::Vector3f(0.001F, 0.0F, 0.0F);
    EXPECT_NEAR(p.x(), 4'000'000.124, 1e-6);
}

TEST(CheckRigid, AcceptsRotationsRejectsOthers) {
    EXPECT_TRUE(check_rigid(SE3::from_yaw(1.0, {1, 2, 3}).matrix()).ok);

    Eigen::Matrix4d scaled = Eigen::Matrix4d::Identity();
    scaled(0, 0) = 1.01;
    const RigidCheck scaled_check = check_rigid(scaled);
    EXPECT_FALSE(scaled_check.ok);
    EXPECT_NEAR(scaled_check.orthogonality_error, 1.01 * 1.01 - 1.0, 1e-12);

    Eigen::Matrix4d reflection = Eigen::Matrix4d::Identity();
    reflection(2, 2) = -1.0;
    const RigidCheck reflection_check = check_rigid(reflection);
    EXPECT_FALSE(reflection_check.ok);
    EXPECT_NEAR(reflection_check.determinant, -1.0, 1e-12);

    Eigen::Matrix4d projective = Eigen::Matrix4d::Identity();
    projective(3, 0) = 0.5;
    EXPECT_FALSE(check_rigid(projective).ok);

    Eigen::Matrix4d nan = Eigen::Matrix4d::Identity();
    nan(1, 3) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(check_rigid(nan).ok);
    EXPECT_FALSE(check_rigid(nan).finite);
}

TEST(CheckRigid, ToleratesFloatRoundOff) {
    // Dataset calibrations are often stored in float32: a rotation rounded to 7 digits passes.
    Eigen::Matrix4d m = SE3::from_yaw(0.123456, {1, 2, 3}).matrix();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            m(r, c) = static_cast<double>(static_cast<float>(m(r, c)));
    }
    EXPECT_TRUE(check_rigid(m).ok);
}

}  // namespace
}  // namespace zopp::core
