// SPDX-License-Identifier: MIT
#include "zopp/core/camera.hpp"

#include <gtest/gtest.h>

namespace zopp::core {
namespace {

const Intrinsics kK{1000.0, 1000.0, 640.0, 360.0};

TEST(PinholeCamera, KnownPointLandsOnKnownPixel) {
    const PinholeCamera camera(1280, 720, kK);
    // u = fx * x / z + cx = 1000 * 1 / 10 + 640; v = 1000 * 0.5 / 10 + 360.
    const auto pixel = camera.project({1.0, 0.5, 10.0});
    ASSERT_TRUE(pixel.has_value());
    EXPECT_DOUBLE_EQ(pixel->x(), 740.0);
    EXPECT_DOUBLE_EQ(pixel->y(), 410.0);
    EXPECT_TRUE(camera.in_image(*pixel));
    // The optical axis lands on the principal point.
    EXPECT_DOUBLE_EQ(camera.project({0.0, 0.0, 3.0})->x(), 640.0);
}

TEST(PinholeCamera, KnownPointWithDistortion) {
    // Hand-computed from the plumb-bob model: normalised (0.1, 0.05), r^2 = 0.0125,
    // radial = 1 - 0.1 r^2 = 0.99875; tangential dx = 2 p1 x y + p2 (r^2 + 2 x^2) = 7.5e-5,
    // dy = p1 (r^2 + 2 y^2) + 2 p2 x y = 3.75e-5; distorted (0.09995, 0.049975).
    const Distortion d{DistortionModel::kRadialTangential, -0.1, 0.0, 0.001, 0.002, 0.0};
    const PinholeCamera camera(1280, 720, kK, d);
    const auto pixel = camera.project({1.0, 0.5, 10.0});
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR(pixel->x(), 739.95, 1e-9);
    EXPECT_NEAR(pixel->y(), 409.975, 1e-9);
}

TEST(PinholeCamera, RejectsPointsBehindOrOnThePlane) {
    const PinholeCamera camera(1280, 720, kK);
    EXPECT_FALSE(camera.project({0.0, 0.0, -5.0}).has_value());
    EXPECT_FALSE(camera.project({1.0, 0.0, 0.0}).has_value());
    EXPECT_FALSE(camera.project({0.0, 0.0, std::numeric_limits<double>::quiet_NaN()}).has_value());
}

TEST(PinholeCamera, InImageUsesPixelCentres) {
    const PinholeCamera camera(100, 50, {100.0, 100.0, 50.0, 25.0});
    EXPECT_TRUE(camera.in_image({-0.5, -0.5}));
    EXPECT_TRUE(camera.in_image({99.49, 49.49}));
    EXPECT_FALSE(camera.in_image({99.5, 10.0}));
    EXPECT_FALSE(camera.in_image({10.0, 49.5}));
    EXPECT_FALSE(camera.in_image({-0.51, 10.0}));
}

class RoundTrip : public ::testing::TestWithParam<Distortion> {};

TEST_P(RoundTrip, UnprojectInvertsProject) {
    const PinholeCamera camera(1920, 1280, {2000.0, 2010.0, 950.0, 640.0}, GetParam());
    for (double u = 0.0; u < 1920.0; u += 95.0) {
        for (double v = 0.0; v < 1280.0; v += 80.0) {
            for (const double depth_m : {0.5, 7.0, 80.0}) {
                const Eigen::Vector3d p_camera = camera.unproject({u, v}, depth_m);
                EXPECT_NEAR(p_camera.z(), depth_m, 1e-12);
                const auto pixel = camera.project(p_camera);
                ASSERT_TRUE(pixel.has_value());
                EXPECT_NEAR(pixel->x(), u, 1e-6) << "v=" << v << " depth=" << depth_m;
                EXPECT_NEAR(pixel->y(), v, 1e-6);
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Models,
                         RoundTrip,
                         ::testing::Values(Distortion{},
                                           // Coefficients of the order of Waymo's front camera.
                                           Distortion{DistortionModel::kRadialTangential, 0.04,
                                                      -0.33, 0.0006, -0.0003, 0.0},
                                           Distortion{DistortionModel::kRadialTangential, -0.25,
                                                      0.07, 0.001, -0.002, -0.008}));

TEST(PinholeCamera, RejectsPointsWhereDistortionFoldsBack) {
    // With k1 = -0.3 the radius r (1 - 0.3 r^2) peaks at r = 1/sqrt(0.9) ~ 1.054; a point at
    // r = 2 (63 degrees off axis) would wrongly project back inside the image.
    const Distortion d{DistortionModel::kRadialTangential, -0.3, 0.0, 0.0, 0.0, 0.0};
    const PinholeCamera camera(1280, 720, kK, d);
    EXPECT_NEAR(std::sqrt(camera.max_valid_radius2()), 1.0 / std::sqrt(0.9), 2e-3);
    EXPECT_TRUE(camera.project({1.0, 0.0, 1.0}).has_value());
    EXPECT_FALSE(camera.project({2.0, 0.0, 1.0}).has_value());
    // Without distortion there is no limit.
    EXPECT_TRUE(std::isinf(PinholeCamera(1280, 720, kK).max_valid_radius2()));
}

}  // namespace
}  // namespace zopp::core
