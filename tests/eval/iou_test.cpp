// SPDX-License-Identifier: MIT
// Test vectors of waymo-open-dataset metrics/iou_test.cc, plus analytic cases.
#include "zopp/eval/iou.hpp"

#include <numbers>

#include <gtest/gtest.h>

namespace zopp::eval {
namespace {

constexpr double kPi = std::numbers::pi;

core::Box3 box(double x, double y, double z, double l, double w, double h, double heading) {
    return {{x, y, z}, {l, w, h}, heading};
}

TEST(Iou, WaymoVectors) {
    const core::Box3 b1 = box(0, 0, 0, 1, 2, 2, 0);
    EXPECT_NEAR(iou_3d(b1, box(0.5, 0, 0, 1, 4, 4, 0)), 2.0 / 18.0, 1e-12);
    EXPECT_NEAR(iou_3d(b1, box(0.5, 0, 0, 1, 4, 4, kPi / 2)), 2.0 / 18.0, 1e-12);
    EXPECT_NEAR(iou_3d(b1, box(0.5, 0, 0, 1, 4, 2, kPi / 4)), 0.24074958176697656, 1e-12);
    EXPECT_NEAR(iou_bev(b1, box(0.5, 0, 0, 1, 4, 2, kPi / 4)), 0.24074958176697656, 1e-12);
    EXPECT_EQ(iou_3d(b1, box(0, 0, 0, 1, 1e-12, 2, 0)), 0.0);  // tiny box
    EXPECT_NEAR(iou_3d(b1, box(0, 0, 0, 1, 1.01e-2, 2, 0)), 0.00505, 1e-12);
}

TEST(Iou, Analytic) {
    const core::Box3 car = box(10, -3, 0.8, 4.5, 1.9, 1.6, 0.3);
    EXPECT_NEAR(iou_3d(car, car), 1.0, 1e-12);
    core::Box3 flipped = car;
    flipped.heading_rad += kPi;  // same footprint
    EXPECT_NEAR(iou_3d(car, flipped), 1.0, 1e-12);
    core::Box3 shifted = car;
    shifted.center.z() += 1.6;  // stacked: touching faces only
    EXPECT_EQ(iou_3d(car, shifted), 0.0);
    core::Box3 far = car;
    far.center.x() += 100.0;
    EXPECT_EQ(iou_3d(car, far), 0.0);
    // Half the length overlapping along the heading: I = V/2, U = 3V/2.
    core::Box3 half = car;
    half.center += 2.25 * Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0);
    EXPECT_NEAR(iou_3d(car, half), 1.0 / 3.0, 1e-12);
}

TEST(HeadingAccuracy, WrapsAndScales) {
    EXPECT_DOUBLE_EQ(heading_accuracy(0.3, 0.3), 1.0);
    EXPECT_NEAR(heading_accuracy(0.0, kPi), 0.0, 1e-12);
    EXPECT_NEAR(heading_accuracy(kPi - 0.1, -kPi + 0.1), 1.0 - 0.2 / kPi, 1e-12);
    EXPECT_NEAR(heading_accuracy(0.0, kPi / 2), 0.5, 1e-12);
}

}  // namespace
}  // namespace zopp::eval
