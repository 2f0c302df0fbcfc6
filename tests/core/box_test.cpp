// SPDX-License-Identifier: MIT
#include "zopp/core/box.hpp"

#include <numbers>

#include <gtest/gtest.h>

#include "zopp/core/angle.hpp"

namespace zopp::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Box3, CornersOfAYawedBox) {
    // A 4 x 2 x 1.5 m box at (10, 5, 1) facing +y (heading 90 degrees): its front-left corner is
    // 2 m along +y and 1 m along -x (left of +y is -x).
    const Box3 box{{10.0, 5.0, 1.0}, {4.0, 2.0, 1.5}, kPi / 2};
    const auto corners = box_corners(box);
    EXPECT_TRUE(corners[0].isApprox(Eigen::Vector3d(9.0, 7.0, 0.25), 1e-12));
    EXPECT_TRUE(corners[1].isApprox(Eigen::Vector3d(9.0, 3.0, 0.25), 1e-12));
    EXPECT_TRUE(corners[2].isApprox(Eigen::Vector3d(11.0, 3.0, 0.25), 1e-12));
    EXPECT_TRUE(corners[3].isApprox(Eigen::Vector3d(11.0, 7.0, 0.25), 1e-12));
    EXPECT_TRUE(corners[4].isApprox(Eigen::Vector3d(9.0, 7.0, 1.75), 1e-12));
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& c : corners)
        mean += c / 8.0;
    EXPECT_TRUE(mean.isApprox(box.center, 1e-12));
    EXPECT_DOUBLE_EQ(box_volume_m3(box), 12.0);
}

TEST(Box3, PointInBox) {
    const Box3 box{{0.0, 0.0, 0.0}, {4.0, 2.0, 2.0}, kPi / 4};
    // Along the heading diagonal, 1.9 m from the centre: inside; 2.1 m: outside.
    const Eigen::Vector3d heading(std::cos(kPi / 4), std::sin(kPi / 4), 0.0);
    EXPECT_TRUE(box_contains(box, 1.9 * heading));
    EXPECT_FALSE(box_contains(box, 2.1 * heading));
    // (1.5, 0, 0) is inside an axis-aligned 4 x 2 box but outside the rotated one (its lateral
    // offset is 1.06 m > 1 m).
    EXPECT_FALSE(box_contains(box, {1.5, 0.0, 0.0}));
    EXPECT_TRUE(box_contains(box, {1.5, 0.0, 0.0}, 0.1));
    EXPECT_FALSE(box_contains(box, {0.0, 0.0, 1.01}));
    EXPECT_TRUE(box_contains(box, {0.0, 0.0, 1.0}));  // on the boundary
    for (const auto& corner : box_corners(box))
        EXPECT_TRUE(box_contains(box, corner, 1e-9));
}

TEST(Box3, TransformBetweenFrames) {
    // A box ahead of the ego vehicle, seen from the world: the vehicle at (100, 50) facing +y.
    const SE3 T_world_vehicle = SE3::from_yaw(kPi / 2, {100.0, 50.0, 0.0});
    const Box3 in_vehicle{{10.0, 0.0, 1.0}, {4.5, 1.9, 1.6}, 0.1};
    const Box3 in_world = transform_box(T_world_vehicle, in_vehicle);
    EXPECT_TRUE(in_world.center.isApprox(Eigen::Vector3d(100.0, 60.0, 1.0), 1e-12));
    EXPECT_NEAR(in_world.heading_rad, kPi / 2 + 0.1, 1e-12);
    EXPECT_EQ(in_world.size, in_vehicle.size);
    const Box3 back = transform_box(T_world_vehicle.inverse(), in_world);
    EXPECT_TRUE(back.center.isApprox(in_vehicle.center, 1e-12));
    EXPECT_NEAR(back.heading_rad, 0.1, 1e-12);
}

TEST(Box3, TransformWrapsHeading) {
    const Box3 box{{0, 0, 0}, {1, 1, 1}, 3.0};
    const Box3 turned = transform_box(SE3::from_yaw(1.0, Eigen::Vector3d::Zero()), box);
    EXPECT_NEAR(turned.heading_rad, 4.0 - 2 * kPi, 1e-12);
}

TEST(WrapAngle, IntoHalfOpenInterval) {
    EXPECT_DOUBLE_EQ(wrap_angle_rad(kPi), kPi);
    EXPECT_DOUBLE_EQ(wrap_angle_rad(-kPi), kPi);
    EXPECT_NEAR(wrap_angle_rad(3 * kPi / 2), -kPi / 2, 1e-12);
    EXPECT_NEAR(wrap_angle_rad(-7.0), -7.0 + 2 * kPi, 1e-12);
    EXPECT_DOUBLE_EQ(wrap_angle_rad(0.5), 0.5);
}

}  // namespace
}  // namespace zopp::core
