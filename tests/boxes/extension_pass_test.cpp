// SPDX-License-Identifier: MIT
// The extensions' second pass (BoxesInterpretation, issue 21's memory per job): fed the frames'
// returns one at a time it gives exactly what interpret_boxes gives with every frame's index in
// memory, while holding at most dynamic_extend_frames + kBlockFrames indexes whatever the
// sequence length.
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "zopp/boxes/interpret.hpp"
#include "zopp/completion/completion.hpp"

namespace zopp::boxes {
namespace {

struct Scene {
    std::vector<FrameContext> frames;
    std::vector<TrackPoints> tracks;
    std::vector<std::vector<core::PointXYZI>> clouds;  // every object's returns, per frame
};

// The ego drives along x at 8 m/s (10 Hz); cars parked at y = +-5 m and cars driving beside it
// at 6 m/s, each seen on the two faces toward the sensor. The 2D stage missed the parked cars
// before frame n / 3 (the static extension's frames) and the driving ones outside frames
// [n / 3, 2 n / 3) and in a 6-frame gap (the dynamic extension's chains before, after and
// across), so every kind of extension crosses blocks of the second pass.
Scene make_scene(std::size_t n, std::size_t n_tracks) {
    Scene s;
    s.frames.resize(n);
    s.clouds.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        FrameContext& f = s.frames[i];
        f.timestamp_s = 0.1 * static_cast<double>(i);
        f.T_world_vehicle = core::SE3::from_yaw(0.0, {8.0 * f.timestamp_s, 0.0, 0.0});
        f.sensor_vehicle = {1.5, 0.0, 2.0};
    }
    const std::size_t gap = n / 2;
    for (std::size_t k = 0; k < n_tracks; ++k) {
        TrackPoints t;
        t.id = static_cast<std::uint32_t>(k + 1);
        t.class_id = core::ClassId::kCar;
        const bool moving = k % 2 == 1;
        const double y = (k % 4 < 2) ? -5.0 : 5.0;
        const double x0 = 10.0 * static_cast<double>(k / 2);
        for (std::size_t i = 0; i < n; ++i) {
            const FrameContext& f = s.frames[i];
            const double cx = x0 + (moving ? 6.0 * f.timestamp_s : 0.0);
            const Eigen::Vector3d sensor_w = f.T_world_vehicle * f.sensor_vehicle;
            const double near_x = sensor_w.x() < cx ? cx - 2.25 : cx + 2.25;
            const double near_y = y < 0.0 ? y + 0.9 : y - 0.9;
            const core::SE3 T_vehicle_world = f.T_world_vehicle.inverse();
            ObjectFrame of{i, {}};
            for (double z = 0.3; z < 1.6; z += 0.3) {
                for (double u = -2.25; u <= 2.25; u += 0.1)
                    of.points.push_back(T_vehicle_world * Eigen::Vector3d(cx + u, near_y, z));
                for (double v = -0.9; v <= 0.9; v += 0.1)
                    of.points.push_back(T_vehicle_world * Eigen::Vector3d(near_x, y + v, z));
            }
            for (const Eigen::Vector3d& p : of.points)
                s.clouds[i].push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z()), 0.0F});
            const bool seen =
                moving ? (i >= n / 3 && i < 2 * n / 3 && (i < gap || i >= gap + 6)) : i >= n / 3;
            if (seen) t.frames.push_back(std::move(of));
        }
        s.tracks.push_back(std::move(t));
    }
    return s;
}

// The streaming pass over the scene's frames: each frame's index built only when it is added.
BoxesResult two_pass(const Scene& s, const BoxesConfig& config, std::size_t* max_held) {
    const auto completer = completion::make_completer({});
    BoxesInterpretation b(s.tracks, s.frames, config, *completer);
    EXPECT_TRUE(b.needs_returns());
    for (std::size_t i = 0; i < s.frames.size(); ++i)
        b.add_returns(i, ObstacleIndex(s.clouds[i], {}));
    *max_held = b.max_held_frames();
    return b.finish();
}

BoxesResult in_memory(Scene s, const BoxesConfig& config) {
    for (std::size_t i = 0; i < s.frames.size(); ++i)
        s.frames[i].obstacles = ObstacleIndex(s.clouds[i], {});
    return interpret_boxes(s.tracks, s.frames, config, *completion::make_completer({}));
}

void expect_same(const BoxesResult& a, const BoxesResult& b) {
    ASSERT_EQ(a.tracks.size(), b.tracks.size());
    EXPECT_EQ(a.counts.boxes, b.counts.boxes);
    EXPECT_EQ(a.counts.extended_boxes, b.counts.extended_boxes);
    for (std::size_t t = 0; t < a.tracks.size(); ++t) {
        ASSERT_EQ(a.tracks[t].boxes.size(), b.tracks[t].boxes.size()) << "track " << t;
        for (std::size_t k = 0; k < a.tracks[t].boxes.size(); ++k) {
            const core::TrackBox& x = a.tracks[t].boxes[k];
            const core::TrackBox& y = b.tracks[t].boxes[k];
            EXPECT_EQ(x.frame, y.frame);
            EXPECT_EQ(x.box.center, y.box.center) << "track " << t << " frame " << x.frame;
            EXPECT_EQ(x.box.size, y.box.size);
            EXPECT_EQ(x.box.heading_rad, y.box.heading_rad);
            EXPECT_EQ(x.score, y.score);
            EXPECT_EQ(x.num_points, y.num_points);
        }
    }
}

TEST(ExtensionPass, EqualsTheInMemoryInterpretationAndHoldsABoundedWindow) {
    const Scene s = make_scene(96, 4);
    const BoxesConfig config;
    std::size_t held = 0;
    const BoxesResult streamed = two_pass(s, config, &held);
    const BoxesResult all = in_memory(s, config);
    expect_same(streamed, all);
    // Every kind of extension ran: the two parked cars in frames 0..31, the two driving ones
    // before, after and across their gap.
    EXPECT_GT(all.counts.extended_boxes, 2U * 32U + 2U * 6U);
    const auto boxed = [&](std::size_t t, std::size_t frame) {
        for (const core::TrackBox& b : all.tracks[t].boxes)
            if (b.frame == frame) return true;
        return false;
    };
    EXPECT_TRUE(boxed(0, 0));   // parked, before its labels (frame 32 on)
    EXPECT_TRUE(boxed(1, 31));  // driving: the chain before its first observation (frame 32)
    EXPECT_TRUE(boxed(1, 5));   // ... 27 frames back, across two blocks
    EXPECT_TRUE(boxed(1, 50));  // its gap (frames 48..53)
    EXPECT_TRUE(boxed(1, 64));  // the chain after its last observation (frame 63)
    EXPECT_LE(held, config.dynamic_extend_frames + BoxesInterpretation::kBlockFrames);
}

// The window is the backward chain's reach, not the sequence: a shorter chain holds fewer
// frames, a longer sequence no more.
TEST(ExtensionPass, WindowFollowsTheChainLengthNotTheSequence) {
    BoxesConfig config;
    config.dynamic_extend_frames = 5;
    std::size_t held_short = 0, held_long = 0;
    const Scene short_scene = make_scene(60, 2);
    expect_same(two_pass(short_scene, config, &held_short), in_memory(short_scene, config));
    const Scene long_scene = make_scene(180, 2);
    expect_same(two_pass(long_scene, config, &held_long), in_memory(long_scene, config));
    EXPECT_EQ(held_short, 5U + BoxesInterpretation::kBlockFrames);
    EXPECT_EQ(held_long, held_short);
}

TEST(ExtensionPass, FramesOutOfOrderOrMissingAreRefused) {
    const Scene s = make_scene(40, 2);
    const auto completer = completion::make_completer({});
    BoxesInterpretation b(s.tracks, s.frames, {}, *completer);
    EXPECT_THROW(b.add_returns(1, ObstacleIndex(s.clouds[1], {})), std::logic_error);
    b.add_returns(0, ObstacleIndex(s.clouds[0], {}));
    EXPECT_THROW((void)b.finish(), std::logic_error);  // 1 of 40 frames added
}

// Without the second pass (no returns added) nothing is extended: the observed boxes only, as
// with empty indexes.
TEST(ExtensionPass, NoReturnsNoExtension) {
    const Scene s = make_scene(40, 2);
    const auto completer = completion::make_completer({});
    BoxesInterpretation b(s.tracks, s.frames, {}, *completer);
    const BoxesResult r = b.finish();
    EXPECT_EQ(r.counts.extended_boxes, 0U);
    expect_same(r, interpret_boxes(s.tracks, s.frames, {}, *completer));
}

// An observed frame where lift kept 3 of a driving car's returns (session 8, s8-lift): scored on
// its 3 points it ranked far below the extension boxes that the gap beside it got from the same
// kind of returns. With observed_score_floor it scores what an extension box on its own returns
// would, within 1 % of theirs.
TEST(ExtensionPass, AnObservedFrameScoresNoLowerThanAnExtensionOnItsReturns) {
    Scene s = make_scene(96, 4);
    TrackPoints& driving = s.tracks[1];
    constexpr std::size_t kThin = 40;
    for (ObjectFrame& of : driving.frames)
        if (of.frame == kThin) of.points.resize(3);
    const auto scores = [&](const BoxesConfig& config, double& thin, double& gap_min) {
        const BoxesResult r = in_memory(s, config);
        gap_min = 1.0;
        for (const core::TrackBox& b : r.tracks[1].boxes) {
            if (b.frame == kThin) thin = b.score;
            if (b.frame >= 48 && b.frame < 54) gap_min = std::min(gap_min, b.score);
        }
    };
    BoxesConfig config;
    ASSERT_TRUE(config.observed_score_floor);
    double thin = 0.0, gap_min = 0.0;
    scores(config, thin, gap_min);
    // The gap's boxes are placed on the returns (locate_on_returns), the thin frame's is its own
    // 3-point fit, so their boxes hold a few returns more: 0.4999 against 0.4991 here.
    EXPECT_GT(thin, 0.99 * gap_min);
    config.observed_score_floor = false;
    scores(config, thin, gap_min);
    EXPECT_LT(thin, 0.5 * gap_min);
}

}  // namespace
}  // namespace zopp::boxes
