// SPDX-License-Identifier: MIT
// Box interpretation with known answers: L-shape fits of exact rectangles, FPS, smoothing,
// completion, motion state, and whole tracks (a passing static car, a moving car, degenerate
// tracks), plus thread-count independence.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "zopp/boxes/fps.hpp"
#include "zopp/boxes/height.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/lshape.hpp"
#include "zopp/boxes/motion.hpp"
#include "zopp/boxes/obstacles.hpp"
#include "zopp/boxes/reexpress.hpp"
#include "zopp/boxes/smoothing.hpp"
#include "zopp/completion/completion.hpp"
#include "zopp/core/angle.hpp"

namespace zopp::boxes {
namespace {

constexpr double kPi = std::numbers::pi;

// An angle's distance from 0 modulo pi, in [0, pi / 2].
double angle_gap_pi(double a) {
    const double d = std::fmod(std::abs(a), kPi);
    return std::min(d, kPi - d);
}

// Points on the two faces of a rectangle (length l along yaw, width w) that a sensor at
// `sensor` sees: the faces whose outward normal points toward it. 0.05 m spacing.
std::vector<Eigen::Vector3d> visible_faces(const Eigen::Vector2d& center,
                                           double l,
                                           double w,
                                           double yaw,
                                           const Eigen::Vector2d& sensor,
                                           double z0 = 0.3,
                                           double z1 = 1.5) {
    std::vector<Eigen::Vector3d> out;
    const Eigen::Vector2d ax(std::cos(yaw), std::sin(yaw)), ay(-std::sin(yaw), std::cos(yaw));
    const Eigen::Vector2d rel = sensor - center;
    const double sx = rel.dot(ax) > 0 ? 1.0 : -1.0, sy = rel.dot(ay) > 0 ? 1.0 : -1.0;
    for (double z = z0; z <= z1 + 1e-9; z += 0.3) {
        for (double u = -l / 2; u <= l / 2 + 1e-9; u += 0.05) {
            const Eigen::Vector2d p = center + u * ax + sy * (w / 2) * ay;
            out.emplace_back(p.x(), p.y(), z);
        }
        for (double v = -w / 2; v <= w / 2 + 1e-9; v += 0.05) {
            const Eigen::Vector2d p = center + sx * (l / 2) * ax + v * ay;
            out.emplace_back(p.x(), p.y(), z);
        }
    }
    return out;
}

// Points as a LiDAR cloud (intensity 0), for the obstacle index and the highest beam.
std::vector<core::PointXYZI> cloud_of(const std::vector<Eigen::Vector3d>& points) {
    std::vector<core::PointXYZI> cloud;
    for (const Eigen::Vector3d& p : points)
        cloud.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z()), 0.0F});
    return cloud;
}

std::vector<Eigen::Vector2d> bev(const std::vector<Eigen::Vector3d>& p) {
    std::vector<Eigen::Vector2d> out;
    for (const auto& q : p)
        out.push_back(q.head<2>());
    return out;
}

class LShape : public ::testing::TestWithParam<LShapeCriterion> {};

TEST_P(LShape, RecoversYawAndSizeOfAnL) {
    for (const double yaw : {0.0, 0.4, 1.2, -0.7}) {
        auto pts = bev(visible_faces({10.0, 5.0}, 4.5, 1.8, yaw, {0.0, 0.0}));
        if (GetParam() == LShapeCriterion::kArea) {
            // The smallest rectangle around an L alone can lie along its hypotenuse (Zhang et
            // al. note the area criterion's weakness): give it the whole outline.
            const auto far = bev(visible_faces({10.0, 5.0}, 4.5, 1.8, yaw, {20.0, 10.0}));
            pts.insert(pts.end(), far.begin(), far.end());
        }
        LShapeConfig config;
        config.criterion = GetParam();
        config.angle_step_rad = 0.5 * kPi / 180.0;
        const auto r = fit_lshape(pts, config);
        ASSERT_TRUE(r);
        // yaw modulo pi/2; the longer extent is the length.
        const double gap = std::fmod(std::abs(r->yaw_rad - yaw) + 4 * kPi, kPi / 2);
        EXPECT_LT(std::min(gap, kPi / 2 - gap), 0.5 * kPi / 180.0 + 1e-9) << yaw;
        const double l = std::max(r->extent1_m, r->extent2_m);
        const double w = std::min(r->extent1_m, r->extent2_m);
        EXPECT_NEAR(l, 4.5, 0.05) << yaw;
        EXPECT_NEAR(w, 1.8, 0.05) << yaw;
        EXPECT_NEAR(r->center.x(), 10.0, 0.05);
        EXPECT_NEAR(r->center.y(), 5.0, 0.05);
    }
}

INSTANTIATE_TEST_SUITE_P(Criteria,
                         LShape,
                         ::testing::Values(LShapeCriterion::kArea,
                                           LShapeCriterion::kCloseness,
                                           LShapeCriterion::kVariance));

TEST(LShapeDegenerate, EmptyOnePointAndCollinear) {
    EXPECT_FALSE(fit_lshape({}, {}));
    const std::vector<Eigen::Vector2d> one{{3.0, 4.0}};
    const auto r1 = fit_lshape(one, {});
    ASSERT_TRUE(r1);
    EXPECT_EQ(r1->extent1_m, 0.0);
    EXPECT_NEAR(r1->center.x(), 3.0, 1e-12);
    std::vector<Eigen::Vector2d> line;
    for (int i = 0; i < 20; ++i)
        line.emplace_back(0.1 * i, 0.1 * i);
    const auto r2 = fit_lshape(line, {});
    ASSERT_TRUE(r2);
    EXPECT_LT(std::min(r2->extent1_m, r2->extent2_m), 1e-9);
    EXPECT_NEAR(std::max(r2->extent1_m, r2->extent2_m), std::hypot(1.9, 1.9), 1e-6);
}

TEST(Fps, KeepsExtremesAndIsComplete) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i <= 100; ++i)
        pts.emplace_back(0.01 * i, 0.0, 0.0);
    std::vector<double> scratch;
    const auto idx = farthest_point_sampling(pts, 3, scratch);
    ASSERT_EQ(idx.size(), 3U);
    // Farthest from the centroid first (an end), then the other end, then the middle.
    EXPECT_TRUE((idx[0] == 0 && idx[1] == 100) || (idx[0] == 100 && idx[1] == 0));
    EXPECT_EQ(idx[2], 50U);
    EXPECT_EQ(farthest_point_sampling(pts, 500, scratch).size(), pts.size());
    EXPECT_TRUE(farthest_point_sampling({}, 5, scratch).empty());
}

TEST(Smoothing, ReplacesAnOutlierAndRecoversVelocity) {
    std::vector<double> t;
    std::vector<Eigen::Vector2d> c;
    for (int i = 0; i < 30; ++i) {
        t.push_back(0.1 * i);
        c.emplace_back(8.0 * 0.1 * i, 2.0);
    }
    c[15].y() += 2.0;  // one misfit
    const SmoothedTrajectory s = smooth_trajectory(t, c, {});
    EXPECT_EQ(s.outliers_replaced, 1U);
    for (std::size_t i = 2; i < 28; ++i) {
        EXPECT_NEAR(s.position_m[i].y(), 2.0, 0.05) << i;
        EXPECT_NEAR(s.velocity_mps[i].x(), 8.0, 0.3) << i;
    }
}

TEST(Completion, MirrorsAboutTheLongAxisToThePriorWidth) {
    completion::CompletionConfig config;
    const auto completer = completion::make_completer(config);
    // A car's near side only (y = -0.9), seen from y = -10: x along the long axis.
    std::vector<Eigen::Vector3d> pts;
    for (double x = -2.3; x <= 2.3; x += 0.1)
        pts.emplace_back(x, -0.9, 1.0);
    const std::vector<Eigen::Vector2d> views{{0.0, -10.0}};
    const auto r = completer->complete({core::ClassId::kCar, pts, views});
    EXPECT_TRUE(r.completed_width);
    double lo = 1e9, hi = -1e9;
    for (const auto& p : r.points) {
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
    }
    EXPECT_NEAR(lo, -0.9, 1e-9);
    const double w =
        completion::default_size_priors()[static_cast<std::size_t>(core::ClassId::kCar)].width_m;
    EXPECT_NEAR(hi - lo, 0.95 * w, 1e-6);
    // Disabled: the input comes back unchanged.
    config.enabled = false;
    const auto off =
        completion::make_completer(config)->complete({core::ClassId::kCar, pts, views});
    EXPECT_EQ(off.points.size(), pts.size());
    config.enabled = true;
    config.method = "network";
    EXPECT_THROW((void)completion::make_completer(config), std::invalid_argument);
}

// A sequence of identity-rotation poses; the ego drives +x at ego_speed.
std::vector<FrameContext> frames_of(std::size_t n, double ego_speed) {
    std::vector<FrameContext> f(n);
    for (std::size_t i = 0; i < n; ++i) {
        f[i].timestamp_s = 0.1 * static_cast<double>(i);
        f[i].T_world_vehicle = core::SE3::from_yaw(0.0, {ego_speed * f[i].timestamp_s, 0.0, 0.0});
        f[i].sensor_vehicle = {1.5, 0.0, 2.0};
    }
    return f;
}

// A car (4.5 x 1.8, bottom at z = 0) moving at `speed` along +x from x0, y; points in each
// frame's vehicle frame from the faces the sensor sees.
// A box (l x w, bottom at z = 0, returns from z = 0.3 to z_top) whose world centre at time t is
// center_at(t); points in each frame's vehicle frame from the faces the sensor sees.
template <typename CenterAt>
TrackPoints box_track(const std::vector<FrameContext>& frames,
                      CenterAt center_at,
                      double l,
                      double w,
                      double z_top,
                      core::ClassId class_id,
                      std::uint32_t id) {
    TrackPoints t;
    t.id = id;
    t.class_id = class_id;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const Eigen::Vector2d c_w = center_at(frames[i].timestamp_s);
        const Eigen::Vector3d sensor_w = frames[i].T_world_vehicle * frames[i].sensor_vehicle;
        ObjectFrame of;
        of.frame = i;
        for (const auto& p : visible_faces(c_w, l, w, 0.0, sensor_w.head<2>(), 0.3, z_top))
            of.points.push_back(frames[i].T_world_vehicle.inverse() * p);
        t.frames.push_back(std::move(of));
    }
    return t;
}

// A car (4.5 x 1.8) moving at `speed` along +x from x0, y.
TrackPoints car_track(const std::vector<FrameContext>& frames, double x0, double y, double speed) {
    return box_track(
        frames, [&](double t) { return Eigen::Vector2d(x0 + speed * t, y); }, 4.5, 1.8, 1.5,
        core::ClassId::kCar, 7);
}

// A parked car's boxes carry the long-axis choice's scores (boxes.json's "axis"): the chosen
// hypothesis (its length along the 4.5 m side) costs less than the other; a moving car's boxes
// follow the motion and carry none.
TEST(Interpret, StaticBoxesExplainTheirLongAxis) {
    const auto frames = frames_of(10, 8.0);
    const std::vector<TrackPoints> parked{car_track(frames, 10.0, -6.0, 0.0)};
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(parked, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    ASSERT_FALSE(r.tracks[0].boxes.empty());
    for (const core::TrackBox& b : r.tracks[0].boxes) {
        ASSERT_TRUE(b.axis.has_value()) << b.frame;
        EXPECT_LT(b.axis->cost_chosen, b.axis->cost_other);
        EXPECT_TRUE(b.axis->longer_is_length);
        EXPECT_FALSE(b.axis->hidden_tie_break);
    }
    EXPECT_GT(r.tracks[0].boxes[0].box.size.x(), r.tracks[0].boxes[0].box.size.y());
    const std::vector<TrackPoints> moving{car_track(frames, 12.0, 4.0, 9.0)};
    const BoxesResult m = interpret_boxes(moving, frames, {}, *completer);
    ASSERT_EQ(m.tracks.size(), 1U);
    for (const core::TrackBox& b : m.tracks[0].boxes)
        EXPECT_FALSE(b.axis.has_value()) << b.frame;
}

TEST(Interpret, MovingCarIsDynamicWithASmoothTrajectory) {
    const auto frames = frames_of(20, 5.0);
    const std::vector<TrackPoints> tracks{car_track(frames, 12.0, 4.0, 9.0)};
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(tracks, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    const core::Track& t = r.tracks[0];
    EXPECT_EQ(t.motion, core::MotionState::kDynamic);
    ASSERT_EQ(t.boxes.size(), 20U);
    std::vector<Eigen::Vector3d> world;
    for (const core::TrackBox& b : t.boxes) {
        EXPECT_NEAR(core::wrap_angle_rad(b.box.heading_rad), 0.0, 0.03);  // faces its motion
        EXPECT_NEAR(b.box.size.x(), 4.5, 0.25);
        EXPECT_NEAR(b.box.size.y(), 1.8, 0.15);
        world.push_back(frames[b.frame].T_world_vehicle * b.box.center);
    }
    for (std::size_t i = 0; i < world.size(); ++i) {
        const double truth_x = 12.0 + 9.0 * frames[i].timestamp_s;
        EXPECT_NEAR(world[i].x(), truth_x, 0.25) << i;
        EXPECT_NEAR(world[i].y(), 4.0, 0.1) << i;
        if (i >= 1 && i + 1 < world.size()) {  // smooth: second differences small
            EXPECT_LT((world[i + 1] - 2 * world[i] + world[i - 1]).head<2>().norm(), 0.05) << i;
        }
    }
    EXPECT_EQ(r.counts.dynamic_tracks, 1U);
}

TEST(Interpret, PassedParkedCarIsStaticWithOneWorldBox) {
    const auto frames = frames_of(25, 8.0);
    const std::vector<TrackPoints> tracks{car_track(frames, 10.0, -4.5, 0.0)};
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(tracks, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    const core::Track& t = r.tracks[0];
    EXPECT_EQ(t.motion, core::MotionState::kStatic);
    for (const core::TrackBox& b : t.boxes) {
        const Eigen::Vector3d c = frames[b.frame].T_world_vehicle * b.box.center;
        EXPECT_NEAR(c.x(), 10.0, 0.05);
        EXPECT_NEAR(c.y(), -4.5, 0.05);
        EXPECT_NEAR(b.box.size.x(), 4.5, 0.05);
        EXPECT_NEAR(b.box.size.y(), 1.8, 0.05);
        // Right of the ego: faces the ego's way.
        EXPECT_NEAR(b.box.heading_rad, 0.0, 0.02);
    }
}

// Poses with a poor z (docs/boxes.md): the log's poses put each frame 0.13 m higher than the last
// (1.3 m over 11 frames) with a pitch error of +-0.5 degrees; the levelled poses (what
// ground::level_poses recovers, tests/ground/pose_level_test.cpp) are the true ones. Fused
// through the levelled poses and written through the log's, a parked car is one box in the log's
// world (its truth's world): same centre, size and height in every frame. Fused through the
// log's poses it smears: its per-frame boxes climb with the poses' error.
TEST(Reexpress, ParkedCarFusedThroughLevelledPosesIsOneBoxInTheLogsWorld) {
    const auto levelled = frames_of(11, 8.0);
    auto logged = levelled;
    std::vector<core::SE3> T_levelled, T_logged;
    for (std::size_t i = 0; i < logged.size(); ++i) {
        const double dz = 0.13 * (static_cast<double>(i) - 5.0);
        const double pitch = (i % 2 == 0 ? 1.0 : -1.0) * 0.5 * std::numbers::pi / 180.0;
        const Eigen::Matrix3d R = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).matrix();
        logged[i].T_world_vehicle = levelled[i].T_world_vehicle * core::SE3(R, {0.0, 0.0, dz});
        T_levelled.push_back(levelled[i].T_world_vehicle);
        T_logged.push_back(logged[i].T_world_vehicle);
    }
    const std::vector<TrackPoints> tracks{car_track(levelled, 10.0, -4.5, 0.0)};
    const auto completer = completion::make_completer({});
    BoxesResult fused = interpret_boxes(tracks, levelled, {}, *completer);
    reexpress_boxes(fused.tracks, T_levelled, T_logged);
    ASSERT_EQ(fused.tracks.size(), 1U);
    const core::Track& t = fused.tracks[0];
    EXPECT_EQ(t.motion, core::MotionState::kStatic);
    ASSERT_EQ(t.boxes.size(), 11U);
    const core::Box3 first = core::transform_box(T_logged[0], t.boxes[0].box);
    for (const core::TrackBox& b : t.boxes) {
        const core::Box3 w = core::transform_box(T_logged[b.frame], b.box);
        EXPECT_NEAR((w.center - first.center).norm(), 0.0, 0.01) << "frame " << b.frame;
        EXPECT_NEAR((w.size - first.size).norm(), 0.0, 1e-9);
        EXPECT_NEAR(core::wrap_angle_rad(w.heading_rad - first.heading_rad), 0.0, 0.01);
    }
    EXPECT_NEAR(first.center.x(), 10.0, 0.05);
    EXPECT_NEAR(first.center.y(), -4.5, 0.05);
    EXPECT_NEAR(first.size.x(), 4.5, 0.05);
    // Through the log's poses alone the boxes follow each frame's points: they climb by the
    // poses' error, 1.3 m over the drive.
    const BoxesResult smeared = interpret_boxes(tracks, logged, {}, *completer);
    ASSERT_EQ(smeared.tracks.size(), 1U);
    double z_lo = 1e9, z_hi = -1e9;
    for (const core::TrackBox& b : smeared.tracks[0].boxes) {
        const double z = (T_logged[b.frame] * b.box.center).z();
        z_lo = std::min(z_lo, z);
        z_hi = std::max(z_hi, z);
    }
    EXPECT_GT(z_hi - z_lo, 0.5);
}

TEST(Interpret, CompletionRestoresTheHiddenWidth) {
    // Seen from one side only (ego passes at y = 0, car at y = -6): the far side is hidden.
    const auto frames = frames_of(10, 8.0);
    std::vector<TrackPoints> tracks{car_track(frames, 10.0, -6.0, 0.0)};
    for (auto& f : tracks[0].frames) {  // keep the near side (vehicle y > -5.5) only
        std::vector<Eigen::Vector3d> kept;
        for (const auto& p : f.points)
            if ((frames[f.frame].T_world_vehicle * p).y() > -5.15) kept.push_back(p);
        f.points = kept;
    }
    completion::CompletionConfig off;
    off.enabled = false;
    const BoxesResult without =
        interpret_boxes(tracks, frames, {}, *completion::make_completer(off));
    const BoxesResult with = interpret_boxes(tracks, frames, {}, *completion::make_completer({}));
    ASSERT_EQ(with.tracks.size(), 1U);
    ASSERT_EQ(without.tracks.size(), 1U);
    EXPECT_LT(without.tracks[0].boxes[0].box.size.y(), 0.2);
    EXPECT_NEAR(with.tracks[0].boxes[0].box.size.y(), 0.95 * 1.9, 0.05);
    const Eigen::Vector3d c = frames[0].T_world_vehicle * with.tracks[0].boxes[0].box.center;
    EXPECT_NEAR(c.y(), -5.1 - 0.5 * 0.95 * 1.9, 0.05);
    EXPECT_GT(with.counts.completed_fits, 0U);
}

// A static car seen from a passing ego, each frame a different random third of its faces, and
// a car moving at 1.5 m/s seen the same way. With the ICP threshold at zero every alignment
// error would call the parked car dynamic; the smear (its views' union is no larger than its
// largest view) keeps it static, and the moving car's smear is its displacement.
TEST(Motion, SmearKeepsAStaticObjectStaticWhateverTheIcpDrift) {
    const auto frames = frames_of(20, 8.0);
    std::mt19937 rng(4);
    const auto world_views = [&](double speed) {
        std::vector<std::vector<Eigen::Vector3d>> out;
        const TrackPoints t = car_track(frames, 15.0, -5.0, speed);
        for (const ObjectFrame& f : t.frames) {
            std::vector<Eigen::Vector3d> w;
            for (const Eigen::Vector3d& p : f.points)
                if (rng() % 3 == 0) w.push_back(frames[f.frame].T_world_vehicle * p);
            out.push_back(std::move(w));
        }
        return out;
    };
    MotionConfig config;
    config.static_max_displacement_m = 0.0;
    const MotionEstimate parked = classify_motion(world_views(0.0), 2.3, config);
    EXPECT_EQ(parked.state, core::MotionState::kStatic);
    EXPECT_LT(parked.smear_m, 0.1);
    const MotionEstimate moving = classify_motion(world_views(1.5), 2.3, config);
    EXPECT_EQ(moving.state, core::MotionState::kDynamic);
    // 19 frames of 0.15 m: 2.85 m, less what the 1% trimming and the changing views take.
    EXPECT_GT(moving.smear_m, 1.5);
    EXPECT_LT(moving.smear_m, 2.95);
    config.static_max_smear_m = 0.0;  // off: the ICP alone decides, and drifts
    EXPECT_EQ(classify_motion(world_views(0.0), 2.3, config).state, core::MotionState::kDynamic);
}

// Mask bleeding in two frames puts points 0.5 to 0.9 m beside a parked car; the multi-frame
// support filter drops them and the box keeps the car's width.
TEST(Interpret, SupportFilterDropsSporadicBleeding) {
    const auto frames = frames_of(12, 8.0);
    std::vector<TrackPoints> tracks{car_track(frames, 10.0, -4.5, 0.0)};
    for (const std::size_t f : {3U, 8U}) {
        const double y = f == 3U ? -5.9 : -6.3;  // beside the car, in different voxels
        for (int k = 0; k < 40; ++k) {
            const Eigen::Vector3d w(8.5 + 0.07 * k, y - 0.01 * (k % 5), 0.35);
            tracks[0].frames[f].points.push_back(frames[f].T_world_vehicle.inverse() * w);
        }
    }
    const auto completer = completion::make_completer({});
    BoxesConfig off;
    off.support_voxel_m = 0.0;
    const BoxesResult without = interpret_boxes(tracks, frames, off, *completer);
    const BoxesResult with = interpret_boxes(tracks, frames, {}, *completer);
    ASSERT_EQ(with.tracks.size(), 1U);
    EXPECT_GT(without.tracks[0].boxes[0].box.size.y(), 2.2);
    EXPECT_NEAR(with.tracks[0].boxes[0].box.size.y(), 1.8, 0.05);
    EXPECT_GE(with.counts.unsupported_points, 80U);  // and the odd car point seen once
}

// The 2D stage saw a parked car only in frames 6..11; the LiDAR returns of frames 0..11 (the
// index) show it in every frame, except frame 2 where the index is emptied around it: boxes
// in 11 frames, the 5 new ones counted.
TEST(Interpret, StaticExtensionFindsTheObjectWhereTheLidarSeesIt) {
    auto frames = frames_of(12, 8.0);
    TrackPoints full = car_track(frames, 30.0, -4.5, 0.0);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        std::vector<core::PointXYZI> cloud;
        if (i != 2) cloud = cloud_of(full.frames[i].points);
        cloud.push_back({static_cast<float>(30.0 - 0.8 * static_cast<double>(i)), -4.5F, 0.02F,
                         0.0F});  // road under the car: below the clearance
        frames[i].obstacles = ObstacleIndex(cloud, {});
    }
    TrackPoints seen = full;
    seen.frames.erase(seen.frames.begin(), seen.frames.begin() + 6);
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{seen}, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    std::vector<std::size_t> boxed;
    for (const core::TrackBox& b : r.tracks[0].boxes) {
        boxed.push_back(b.frame);
        const Eigen::Vector3d c = frames[b.frame].T_world_vehicle * b.box.center;
        EXPECT_NEAR(c.x(), 30.0, 0.05);
    }
    EXPECT_EQ(boxed, (std::vector<std::size_t>{0, 1, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
    EXPECT_EQ(r.counts.extended_boxes, 5U);
    BoxesConfig off;
    off.static_extend = false;
    EXPECT_EQ(interpret_boxes(std::vector<TrackPoints>{seen}, frames, off, *completer)
                  .tracks[0]
                  .boxes.size(),
              6U);
}

// Only the rear and a strip of the side of a car parked along the road (the ego drives +x) are
// seen: 1.0 m of its length, all of its 1.8 m width. The longer visible side is the width: the
// rear, seen squarely from behind, shows its whole extent, and no car is 1.8 m long.
TEST(Interpret, PartialViewOfAParkedCarTakesItsLengthAlongTheRoad) {
    const auto frames = frames_of(10, 2.0);
    TrackPoints t = car_track(frames, 40.0, -3.0, 0.0);
    for (ObjectFrame& f : t.frames) {
        std::vector<Eigen::Vector3d> kept;
        for (const Eigen::Vector3d& p : f.points)
            if ((frames[f.frame].T_world_vehicle * p).x() < 38.75) kept.push_back(p);
        f.points = kept;
    }
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{t}, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    const core::TrackBox& b = r.tracks[0].boxes[0];
    EXPECT_NEAR(angle_gap_pi(b.box.heading_rad), 0.0, 0.05);  // along x, either way
    EXPECT_NEAR(b.box.size.y(), 1.8, 0.1);
}

// A truck beside the ego whose returns stop at the LiDAR's highest beam (2.4 m up, the roof
// above it unseen): no beam above its top, so its height is at least the returns' and otherwise
// the class's (the prior truncated at the returns' top). Where the beams are unknown, the
// returns' height stays.
TEST(Interpret, TopCutOffByTheLidarTakesThePriorHeight) {
    auto frames = frames_of(12, 3.0);
    const TrackPoints t = box_track(
        frames, [](double time) { return Eigen::Vector2d(20.0 + 8.0 * time, -6.0); }, 7.6, 2.4, 2.4,
        core::ClassId::kTruck, 3);
    for (FrameContext& f : frames)  // beams from -20 to +2.4 degrees: none above 2.4 m at 6 m
        f.lidars.push_back({core::SE3(), {-0.35, -0.2, -0.1, 0.0, 0.0419}, {}});
    const auto completer = completion::make_completer({});
    const std::vector<TrackPoints> tracks{t};
    BoxesConfig config;
    config.learning.enabled = false;
    const BoxesResult r = interpret_boxes(tracks, frames, config, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    EXPECT_EQ(r.tracks[0].motion, core::MotionState::kDynamic);
    const completion::SizePrior prior = completion::with_spreads(
        completion::default_size_priors()[static_cast<std::size_t>(core::ClassId::kTruck)]);
    const double expected = expected_height(2.1, std::numeric_limits<double>::infinity(),
                                            {prior.height_m, prior.height_sd_m});
    EXPECT_GT(expected, 2.1 + 0.5);
    for (const core::TrackBox& b : r.tracks[0].boxes) {
        EXPECT_NEAR(b.box.size.z(), expected, 0.05);
        EXPECT_NEAR(b.box.center.z(), 0.3 + 0.5 * b.box.size.z(), 0.05);  // bottom: lowest return
    }
    EXPECT_EQ(r.counts.clipped_top_fits, 1U);
    for (FrameContext& f : frames)
        f.lidars.clear();
    const BoxesResult unknown = interpret_boxes(tracks, frames, config, *completer);
    EXPECT_NEAR(unknown.tracks[0].boxes[0].box.size.z(), 2.4 - 0.3, 0.05);  // returns 0.3..2.4
}

// The ego (12 m/s) passes a truck (4 m/s) in the next lane: the truck's visible faces go from
// rear and side to side to front and side, and their centroid slides sideways by up to half its
// width, which bends a centroid-based direction of travel (here by 8 degrees; 30 on the synth
// default drive). The ICP steps of the motion estimate keep the boxes' headings along the lane.
TEST(Interpret, PassedTruckKeepsItsHeading) {
    const std::size_t n = 40;
    auto frames = frames_of(n, 12.0);
    TrackPoints t;
    t.id = 5;
    t.class_id = core::ClassId::kTruck;
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d c_w(14.0 + 4.0 * frames[i].timestamp_s, -3.6);
        const Eigen::Vector3d sensor_w = frames[i].T_world_vehicle * frames[i].sensor_vehicle;
        ObjectFrame of;
        of.frame = i;
        // A spinning LiDAR's view: rays every 0.2 degrees of azimuth, the first hit on the
        // truck's footprint (so the near side is dense, the end faces appear and vanish as the
        // ego passes), on rings every 0.3 m of height.
        const Eigen::Vector2d o = sensor_w.head<2>();
        for (double az = -kPi; az < kPi; az += 0.2 * kPi / 180.0) {
            const Eigen::Vector2d d(std::cos(az), std::sin(az));
            double t0 = 0.0, t1 = 1e9;
            const Eigen::Vector2d lo = c_w - Eigen::Vector2d(3.8, 1.2);
            const Eigen::Vector2d hi = c_w + Eigen::Vector2d(3.8, 1.2);
            for (int k = 0; k < 2; ++k) {
                if (std::abs(d[k]) < 1e-12) {
                    if (o[k] < lo[k] || o[k] > hi[k]) t0 = 2e9;
                    continue;
                }
                double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            if (t0 > t1) continue;
            const Eigen::Vector2d hit = o + t0 * d;
            for (double z = 0.3; z <= 2.1 + 1e-9; z += 0.3)
                of.points.push_back(frames[i].T_world_vehicle.inverse() *
                                    Eigen::Vector3d(hit.x(), hit.y(), z));
        }
        t.frames.push_back(std::move(of));
    }
    const auto completer = completion::make_completer({});
    const std::vector<TrackPoints> tracks{t};
    const auto worst_heading_error = [&](const BoxesConfig& config) {
        const BoxesResult r = interpret_boxes(tracks, frames, config, *completer);
        EXPECT_EQ(r.tracks.size(), 1U);
        double worst = 0.0;
        for (const core::TrackBox& b : r.tracks[0].boxes)
            worst = std::max(worst, std::abs(core::wrap_angle_rad(b.box.heading_rad)));
        return worst;
    };
    // A tight leash on the fits' yaw (2 degrees from the direction of travel) makes the
    // headings show the direction estimate itself.
    BoxesConfig config;
    config.max_yaw_from_motion_rad = 2.0 * kPi / 180.0;
    EXPECT_LT(worst_heading_error(config), 3.0 * kPi / 180.0);
    BoxesConfig centroids_only = config;
    centroids_only.direction_from_icp = false;
    EXPECT_GT(worst_heading_error(centroids_only), 5.0 * kPi / 180.0);  // measured: 7.9
}

// A car at constant velocity whose labels exist only in frames 6..13 of 0..19 (the 2D stage
// saw it only then) and whose returns are in every frame's index but 18 and 19: the dynamic
// extension carries its box into frames 0..5 and 14..17, on its path, at half the score.
TEST(Interpret, DynamicExtensionFollowsTheCarWhereTheLidarSeesIt) {
    auto frames = frames_of(20, 5.0);
    const TrackPoints full = car_track(frames, 12.0, 4.0, 9.0);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        frames[i].obstacles = ObstacleIndex(
            i < 18 ? cloud_of(full.frames[i].points) : std::vector<core::PointXYZI>{}, {});
    }
    TrackPoints seen = full;
    seen.frames.erase(seen.frames.begin() + 14, seen.frames.end());
    seen.frames.erase(seen.frames.begin(), seen.frames.begin() + 6);
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{seen}, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    EXPECT_EQ(r.tracks[0].motion, core::MotionState::kDynamic);
    std::vector<std::size_t> boxed;
    std::vector<double> score(frames.size(), 0.0);
    for (const core::TrackBox& b : r.tracks[0].boxes) {
        boxed.push_back(b.frame);
        score[b.frame] = b.score;
        const Eigen::Vector3d c = frames[b.frame].T_world_vehicle * b.box.center;
        EXPECT_NEAR(c.x(), 12.0 + 9.0 * frames[b.frame].timestamp_s, 0.3) << b.frame;
        EXPECT_NEAR(c.y(), 4.0, 0.1) << b.frame;
    }
    EXPECT_GT(score[2], 0.0);
    EXPECT_LT(score[2], 0.6 * score[6]);
    std::vector<std::size_t> expected(18);
    for (std::size_t i = 0; i < 18; ++i)
        expected[i] = i;
    EXPECT_EQ(boxed, expected);
    EXPECT_EQ(r.counts.extended_boxes, 10U);
    BoxesConfig off;
    off.dynamic_extend_frames = 0;
    EXPECT_EQ(interpret_boxes(std::vector<TrackPoints>{seen}, frames, off, *completer)
                  .tracks[0]
                  .boxes.size(),
              8U);
}

// Before its labels start the car below was slower (a car that accelerated away from a stop):
// the extension's prediction at the start velocity would drift off it, and placing each box on
// the returns keeps it on the car. Its labels also have a gap (frames 12..14), filled the same
// way.
TEST(Interpret, DynamicExtensionFollowsTheReturnsAndFillsGaps) {
    auto frames = frames_of(24, 5.0);
    // Position along x: 3 m/s until t = 0.8 s, then 9 m/s.
    const auto x_at = [](double t) { return 20.0 + (t < 0.8 ? 3.0 * t : 2.4 + 9.0 * (t - 0.8)); };
    const TrackPoints full = box_track(
        frames, [&](double t) { return Eigen::Vector2d(x_at(t), 4.0); }, 4.5, 1.8, 1.5,
        core::ClassId::kCar, 9);
    for (std::size_t i = 0; i < frames.size(); ++i)
        frames[i].obstacles = ObstacleIndex(cloud_of(full.frames[i].points), {});
    TrackPoints seen = full;  // labels in frames 8..11 and 15..23
    seen.frames.erase(seen.frames.begin() + 12, seen.frames.begin() + 15);
    seen.frames.erase(seen.frames.begin(), seen.frames.begin() + 8);
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{seen}, frames, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    std::vector<bool> boxed(frames.size(), false);
    for (const core::TrackBox& b : r.tracks[0].boxes) {
        boxed[b.frame] = true;
        const Eigen::Vector3d c = frames[b.frame].T_world_vehicle * b.box.center;
        EXPECT_NEAR(c.x(), x_at(frames[b.frame].timestamp_s), 0.3) << b.frame;
        EXPECT_NEAR(c.y(), 4.0, 0.15) << b.frame;
    }
    for (std::size_t i = 0; i < frames.size(); ++i)
        EXPECT_TRUE(boxed[i]) << "frame " << i;
    EXPECT_EQ(r.counts.extended_boxes, 8U + 3U);
}

TEST(Obstacles, CountsOneReturnPerVoxelInsideTheBoxAboveTheFloor) {
    std::vector<core::PointXYZI> cloud;
    for (int i = 0; i < 10; ++i)  // a column of 10 voxels at (5.05, 2.05), z 0.05 .. 0.95
        cloud.push_back({5.05F, 2.05F, 0.05F + 0.1F * static_cast<float>(i), 0.0F});
    cloud.push_back({5.06F, 2.04F, 0.52F, 0.0F});  // same voxel as one above: not counted again
    cloud.push_back({7.0F, 2.0F, 0.5F, 0.0F});     // outside the box
    cloud.push_back({std::nanf(""), 2.0F, 0.5F, 0.0F});
    const ObstacleIndex index(cloud, {});
    EXPECT_EQ(index.size(), 11U);
    core::Box3 box;
    box.center = {5.0, 2.0, 0.5};
    box.size = {1.0, 0.4, 1.0};
    box.heading_rad = 0.3;
    EXPECT_EQ(index.count_in_box(box, -1.0), 10U);
    EXPECT_EQ(index.count_in_box(box, 0.3), 7U);  // z 0.35 .. 0.95
    box.center.x() = 6.0;
    EXPECT_EQ(index.count_in_box(box, -1.0), 0U);
    EXPECT_EQ(ObstacleIndex().count_in_box(box, -1.0), 0U);
}

TEST(Interpret, DegenerateTracksFallBackAndAreCounted) {
    const auto frames = frames_of(5, 8.0);
    std::vector<TrackPoints> tracks;
    TrackPoints one;  // one point, one frame
    one.id = 1;
    one.class_id = core::ClassId::kPedestrian;
    one.frames.push_back({2, {{10.0, 3.0, 1.0}}});
    tracks.push_back(one);
    TrackPoints few;  // 2-3 points per frame over frames
    few.id = 2;
    few.class_id = core::ClassId::kCar;
    for (std::size_t i = 0; i < 5; ++i) {
        const double d = 0.8 * static_cast<double>(i);
        few.frames.push_back(
            {i, {{20.0 - d, -4.0, 0.5}, {20.5 - d, -4.0, 0.9}, {21.0 - d, -4.1, 1.2}}});
    }
    tracks.push_back(few);
    TrackPoints line;  // collinear: a wall-like face, one frame
    line.id = 3;
    line.class_id = core::ClassId::kSign;
    ObjectFrame lf;
    lf.frame = 0;
    for (int k = 0; k < 30; ++k)
        lf.points.emplace_back(8.0 + 0.02 * k, 6.0 + 0.02 * k, 2.0);
    line.frames.push_back(lf);
    tracks.push_back(line);
    TrackPoints empty;  // no points at all: no track
    empty.id = 4;
    empty.class_id = core::ClassId::kCar;
    empty.frames.push_back({1, {}});
    tracks.push_back(empty);
    const BoxesResult r = interpret_boxes(tracks, frames, {}, *completion::make_completer({}));
    ASSERT_EQ(r.tracks.size(), 3U);
    for (const core::Track& t : r.tracks) {
        for (const core::TrackBox& b : t.boxes) {
            EXPECT_TRUE(b.box.center.allFinite());
            EXPECT_GT(b.box.size.minCoeff(), 0.0);
            EXPECT_GE(b.score, 0.0);
            EXPECT_LE(b.score, 1.0);
        }
    }
    EXPECT_EQ(r.tracks[0].boxes.size(), 1U);
    EXPECT_NEAR(r.tracks[0].boxes[0].box.size.x(), 0.8, 1e-9);  // pedestrian prior
    EXPECT_EQ(r.counts.single_frame_tracks, 2U);
    EXPECT_GE(r.counts.few_point_fits, 1U);
    EXPECT_EQ(r.counts.collinear_fits, 1U);
    EXPECT_EQ(r.tracks[1].boxes.size(), 5U);
}

TEST(Interpret, IndependentOfThreadCount) {
    const auto frames = frames_of(30, 8.0);
    std::vector<TrackPoints> tracks;
    for (int k = 0; k < 12; ++k) {
        TrackPoints t = car_track(frames, 5.0 + 6.0 * k, k % 2 ? 4.0 : -4.5, k % 3 ? 0.0 : 7.0);
        t.id = static_cast<std::uint32_t>(k + 1);
        tracks.push_back(std::move(t));
    }
    const auto completer = completion::make_completer({});
    BoxesResult one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = interpret_boxes(tracks, frames, {}, *completer);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = interpret_boxes(tracks, frames, {}, *completer);
    }
    ASSERT_EQ(one.tracks.size(), two.tracks.size());
    for (std::size_t i = 0; i < one.tracks.size(); ++i) {
        ASSERT_EQ(one.tracks[i].boxes.size(), two.tracks[i].boxes.size());
        EXPECT_EQ(one.tracks[i].motion, two.tracks[i].motion);
        for (std::size_t j = 0; j < one.tracks[i].boxes.size(); ++j) {
            EXPECT_EQ(one.tracks[i].boxes[j].box.center, two.tracks[i].boxes[j].box.center);
            EXPECT_EQ(one.tracks[i].boxes[j].box.size, two.tracks[i].boxes[j].box.size);
        }
    }
}

// A person's returns come from the torso (0.25-0.3 m deep) at the centre of an annotated box
// that also holds the limbs' sweep: the box is centred on the body, not pushed away from the
// sensor behind the visible surface by half the prior depth (0.33 m too far on the nuScenes
// keyframe). Standing (static) and walking (dynamic), returns from the torso's near half.
std::vector<Eigen::Vector3d> torso_returns(const Eigen::Vector2d& c_w, const FrameContext& f) {
    const Eigen::Vector2d s = (f.T_world_vehicle * f.sensor_vehicle).head<2>();
    const double facing = std::atan2(s.y() - c_w.y(), s.x() - c_w.x());
    std::vector<Eigen::Vector3d> out;
    for (int k = -6; k <= 6; ++k) {
        const double a = facing + 0.25 * k;  // the half of a 0.15 m radius torso facing it
        for (double z = 0.3; z <= 1.7; z += 0.1) {
            const Eigen::Vector3d p_w(c_w.x() + 0.15 * std::cos(a), c_w.y() + 0.15 * std::sin(a),
                                      z);
            out.push_back(f.T_world_vehicle.inverse() * p_w);
        }
    }
    return out;
}

TEST(Interpret, APedestrianIsCentredOnItsBody) {
    const auto frames = frames_of(20, 6.0);
    for (const double speed : {0.0, 1.4}) {
        TrackPoints t;
        t.id = 3;
        t.class_id = core::ClassId::kPedestrian;
        for (std::size_t i = 0; i < frames.size(); ++i) {
            const Eigen::Vector2d c(14.0 + speed * frames[i].timestamp_s, -4.0);
            t.frames.push_back({i, torso_returns(c, frames[i])});
        }
        const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{t}, frames, {},
                                              *completion::make_completer({}));
        ASSERT_EQ(r.tracks.size(), 1U);
        EXPECT_EQ(r.tracks[0].motion,
                  speed > 0.0 ? core::MotionState::kDynamic : core::MotionState::kStatic);
        for (const core::TrackBox& b : r.tracks[0].boxes) {
            const Eigen::Vector3d c = frames[b.frame].T_world_vehicle * b.box.center;
            const double truth_x = 14.0 + speed * frames[b.frame].timestamp_s;
            EXPECT_NEAR(c.x(), truth_x, 0.1) << speed << " frame " << b.frame;
            EXPECT_NEAR(c.y(), -4.0, 0.1) << speed << " frame " << b.frame;
        }
    }
}

}  // namespace
}  // namespace zopp::boxes
