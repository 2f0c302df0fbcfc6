// SPDX-License-Identifier: MIT
// level_poses (zopp/ground/pose_level.hpp) on a drive up a known grade with nuScenes-like poses.
#include "zopp/ground/pose_level.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace zopp::ground {
namespace {

constexpr double kGrade = 0.04;  // the road rises 4 m per 100 m along world x

// A vehicle on the road at world x: pitched with it (nose up), origin on the road. The pose's
// z is the truth (0.04 x) or, as nuScenes gives it, 0 with the pitch kept.
core::SE3 pose(double x, bool true_z) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(-std::atan(kGrade), Eigen::Vector3d::UnitY()).toRotationMatrix();
    return {R, Eigen::Vector3d(x, 0.0, true_z ? kGrade * x : 0.0)};
}

// The ground a frame sees in its vehicle frame: the road plane z = 0 there (the vehicle sits on
// it), sampled every 0.5 m to 30 m, with 2 cm of range noise.
GroundModel frame_ground(std::mt19937& rng) {
    std::normal_distribution<double> noise(0.0, 0.02);
    std::vector<core::PointXYZI> points;
    for (double x = -30.0; x <= 30.0; x += 0.5)
        for (double y = -8.0; y <= 8.0; y += 0.5)
            points.push_back({static_cast<float>(x), static_cast<float>(y),
                              static_cast<float>(noise(rng)), 0.F});
    return build_ground_model(points, GroundConfig{});
}

TEST(PoseLevel, ZeroZPosesOnAGradeAreLiftedOntoTheRoad) {
    std::mt19937 rng(3);
    std::vector<GroundModel> grounds;
    std::vector<core::SE3> poses;
    for (int f = 0; f < 11; ++f) {
        grounds.push_back(frame_ground(rng));
        poses.push_back(pose(4.0 * f, /*true_z=*/false));
    }
    const PoseLevelResult r = level_poses(grounds, poses, PoseLevelConfig{});
    ASSERT_EQ(r.T_world_vehicle.size(), poses.size());
    // Relative heights are the grade's (the datum is free: corrections have zero mean).
    for (std::size_t f = 1; f < poses.size(); ++f) {
        const double rise =
            r.T_world_vehicle[f].translation().z() - r.T_world_vehicle[0].translation().z();
        EXPECT_NEAR(rise, kGrade * 4.0 * static_cast<double>(f), 0.03) << "frame " << f;
        EXPECT_NEAR(r.pitch_rad[f], 0.0, 0.003) << "the pitch was right already";
    }
    EXPECT_TRUE(r.applied);
    EXPECT_GT(r.rms_before_m, 0.3);
    EXPECT_LT(r.rms_after_m, 0.03);
    // A static point seen from every frame now lands at one world height.
    const Eigen::Vector3d world_point(22.0, 1.0, kGrade * 22.0 + 0.8);
    double lo = 1e9, hi = -1e9;
    for (std::size_t f = 0; f < poses.size(); ++f) {
        const Eigen::Vector3d seen =
            pose(4.0 * static_cast<double>(f), true).inverse() * world_point;
        const double z = (r.T_world_vehicle[f] * seen).z();
        lo = std::min(lo, z);
        hi = std::max(hi, z);
    }
    EXPECT_LT(hi - lo, 0.05);
}

TEST(PoseLevel, CorrectPosesAreLeftAlone) {
    std::mt19937 rng(4);
    std::vector<GroundModel> grounds;
    std::vector<core::SE3> poses;
    for (int f = 0; f < 6; ++f) {
        grounds.push_back(frame_ground(rng));
        poses.push_back(pose(3.0 * f, /*true_z=*/true));
    }
    const PoseLevelResult r = level_poses(grounds, poses, PoseLevelConfig{});
    EXPECT_LT(r.rms_before_m, 0.03);
    EXPECT_FALSE(r.applied);  // consistent within noise: left exactly alone
    for (std::size_t f = 0; f < poses.size(); ++f)
        EXPECT_TRUE(r.T_world_vehicle[f].is_approx(poses[f], 1e-12));
}

TEST(PoseLevel, OneFramesPitchErrorIsUndone) {
    // Frame 3's pose is pitched 1 degree nose down too far: its road rises ahead of it in the
    // world. Its correction pitches it back (nose up, negative about +y), the others stay.
    std::mt19937 rng(5);
    std::vector<GroundModel> grounds;
    std::vector<core::SE3> poses;
    const double error_rad = 1.0 * std::numbers::pi / 180.0;
    for (int f = 0; f < 8; ++f) {
        grounds.push_back(frame_ground(rng));
        core::SE3 T = pose(3.0 * f, /*true_z=*/true);
        if (f == 3) {
            const Eigen::Matrix3d e =
                Eigen::AngleAxisd(error_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
            T = core::SE3(T.rotation() * e, T.translation());
        }
        poses.push_back(T);
    }
    const PoseLevelResult r = level_poses(grounds, poses, PoseLevelConfig{});
    ASSERT_TRUE(r.applied);
    EXPECT_NEAR(r.pitch_rad[3], -error_rad, 0.15 * error_rad);
    for (std::size_t f = 0; f < poses.size(); ++f) {
        if (f == 3) continue;
        EXPECT_NEAR(r.pitch_rad[f], 0.0, 0.15 * error_rad) << "frame " << f;
    }
    EXPECT_LT(r.rms_after_m, 0.03);
}

TEST(PoseLevel, FramesWithoutGroundKeepTheirPose) {
    std::vector<GroundModel> grounds(3);
    const std::vector<core::SE3> poses = {pose(0, false), pose(5, false), pose(9, false)};
    const PoseLevelResult r = level_poses(grounds, poses, PoseLevelConfig{});
    for (std::size_t f = 0; f < poses.size(); ++f)
        EXPECT_TRUE(r.T_world_vehicle[f].is_approx(poses[f], 1e-9));
    EXPECT_THROW(
        (void)level_poses(std::span<const GroundModel>(grounds).first(2), poses, PoseLevelConfig{}),
        std::invalid_argument);
}

}  // namespace
}  // namespace zopp::ground
