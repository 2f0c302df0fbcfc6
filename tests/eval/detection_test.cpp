// SPDX-License-Identifier: MIT
#include "zopp/eval/detection.hpp"

#include <numbers>

#include <gtest/gtest.h>

#include "zopp/eval/hungarian.hpp"

namespace zopp::eval {
namespace {

EvalBox vehicle(
    double x, double y, double heading, double score = 1.0, std::uint8_t difficulty = 1) {
    return {{{x, y, 0.8}, {4.5, 1.9, 1.6}, heading}, score, difficulty, 0};
}

std::vector<FrameBoxes> scene() {
    std::vector<FrameBoxes> frames(3);
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const double dx = static_cast<double>(f);
        frames[f].gt = {vehicle(10 + dx, 2, 0.1), vehicle(35 + dx, -4, 1.0),
                        vehicle(60, 8, -2.0, 1.0, 2)};
    }
    return frames;
}

TEST(Hungarian, MaximisesTotalWeight) {
    // Greedy would take (0, 0) = 0.9 and leave 0.1; the best total is 0.8 + 0.85.
    const std::vector<double> w{0.9, 0.8, 0.85, 0.0};
    const auto pairs = max_weight_assignment(w, 2, 2);
    ASSERT_EQ(pairs.size(), 2U);
    EXPECT_EQ(pairs[0], (std::pair<std::size_t, std::size_t>{0, 1}));
    EXPECT_EQ(pairs[1], (std::pair<std::size_t, std::size_t>{1, 0}));
    // Rectangular both ways; zero-weight pairs are not returned.
    EXPECT_EQ(max_weight_assignment({0.0, 0.5, 0.2}, 1, 3),
              (std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}}));
    EXPECT_EQ(max_weight_assignment({0.0, 0.5, 0.2}, 3, 1),
              (std::vector<std::pair<std::size_t, std::size_t>>{{1, 0}}));
}

TEST(Detection, PerfectPredictionsScoreOne) {
    std::vector<FrameBoxes> frames = scene();
    for (FrameBoxes& f : frames)
        f.pred = f.gt;
    const DetectionMetrics m = evaluate_detection(frames, DetectionConfig{});
    for (const LevelMetrics& level : m.level) {
        EXPECT_NEAR(level.ap, 1.0, 1e-12);
        EXPECT_NEAR(level.aph, 1.0, 1e-12);
        EXPECT_NEAR(level.recall, 1.0, 1e-12);
    }
    EXPECT_EQ(m.level[0].num_gt, 6U);
    EXPECT_EQ(m.level[1].num_gt, 9U);
    for (std::size_t shard = 0; shard < 3; ++shard)
        EXPECT_NEAR(m.range[shard][1].ap, 1.0, 1e-12);
}

TEST(Detection, EmptyPredictionsScoreZero) {
    const DetectionMetrics m = evaluate_detection(scene(), DetectionConfig{});
    EXPECT_EQ(m.level[1].ap, 0.0);
    EXPECT_EQ(m.level[1].recall, 0.0);
}

TEST(Detection, OppositeHeadingsGiveApOneAphZero) {
    std::vector<FrameBoxes> frames = scene();
    for (FrameBoxes& f : frames) {
        f.pred = f.gt;
        for (EvalBox& b : f.pred)
            b.box.heading_rad += std::numbers::pi;
    }
    const DetectionMetrics m = evaluate_detection(frames, DetectionConfig{});
    EXPECT_NEAR(m.level[1].ap, 1.0, 1e-12);
    EXPECT_NEAR(m.level[1].aph, 0.0, 1e-12);
}

TEST(Detection, ShiftFailsAtTheRightThreshold) {
    // A 4.5 m box shifted along its heading by s overlaps (4.5 - s) / (4.5 + s): 0.7 at
    // s = 0.794 m. Shifted 0.7 m it matches (IoU 0.731), shifted 0.9 m it does not (0.667).
    for (const auto& [shift, expected_ap] : {std::pair{0.7, 1.0}, std::pair{0.9, 0.0}}) {
        std::vector<FrameBoxes> frames(1);
        frames[0].gt = {vehicle(10, 0, 0.0)};
        frames[0].pred = {vehicle(10 + shift, 0, 0.0)};
        EXPECT_NEAR(evaluate_detection(frames, DetectionConfig{}).level[1].ap, expected_ap, 1e-12)
            << shift;
        DetectionConfig loose;
        loose.iou_threshold = 0.5;  // the pedestrian/cyclist threshold accepts both
        EXPECT_NEAR(evaluate_detection(frames, loose).level[1].ap, 1.0, 1e-12) << shift;
    }
}

TEST(Detection, LevelOneIgnoresMissedLevelTwo) {
    // The L2 object (far, few points) is missed: L1 is perfect, L2 recall is 2/3 per frame.
    std::vector<FrameBoxes> frames = scene();
    for (FrameBoxes& f : frames)
        f.pred = {f.gt[0], f.gt[1]};
    const DetectionMetrics m = evaluate_detection(frames, DetectionConfig{});
    EXPECT_NEAR(m.level[0].ap, 1.0, 1e-12);
    EXPECT_NEAR(m.level[1].recall, 2.0 / 3.0, 1e-12);
    EXPECT_LT(m.level[1].ap, 0.7);
    // The missed object is the 50+ m one: the two nearer shards are perfect.
    EXPECT_NEAR(m.range[0][1].ap, 1.0, 1e-12);
    EXPECT_NEAR(m.range[1][1].ap, 1.0, 1e-12);
    EXPECT_EQ(m.range[2][1].ap, 0.0);
}

TEST(Detection, ScoresOrderTheCurve) {
    // One true positive at score 0.9, one false positive at 0.8, one at 0.95: the best
    // cut-off excludes the low FP, the high FP cannot be excluded without losing the TP.
    std::vector<FrameBoxes> frames(1);
    frames[0].gt = {vehicle(10, 0, 0)};
    frames[0].pred = {vehicle(10, 0, 0, 0.9), vehicle(30, 0, 0, 0.8), vehicle(-20, 0, 0, 0.95)};
    const DetectionMetrics m = evaluate_detection(frames, DetectionConfig{});
    // Recall 1 at precision 1/2 (cut-offs 0.81..0.90) and precision 1/3 below; envelope 1/2.
    EXPECT_NEAR(m.level[1].ap, 0.5, 1e-12);
    EXPECT_NEAR(m.level[1].recall, 1.0, 1e-12);
}

TEST(RangeShard, UsesThreeDimensionalDistance) {
    EXPECT_EQ(range_shard({29.9, 0, 0}), 0U);
    EXPECT_EQ(range_shard({29.9, 0, 3.0}), 1U);  // sqrt(29.9^2 + 9) > 30
    EXPECT_EQ(range_shard({0, -49.99, 0}), 1U);
    EXPECT_EQ(range_shard({50, 0, 0}), 2U);
}

}  // namespace
}  // namespace zopp::eval

namespace zopp::eval {
namespace {

TEST(Detection, RangeShardsMatchWithinTheShard) {
    // Ground truth at 29.8 m, its prediction at 30.3 m (IoU 0.8): a match overall, but in
    // Waymo's RANGE breakdown they fall in different shards: a miss in 0-30, an FP in 30-50.
    std::vector<FrameBoxes> frames(1);
    frames[0].gt = {{{{29.8, 0, 0}, {4.5, 1.9, 1.6}, 0.0}, 1.0, 1, 0}};
    frames[0].pred = {{{{30.3, 0, 0}, {4.5, 1.9, 1.6}, 0.0}, 0.9, 1, 0}};
    const DetectionMetrics m = evaluate_detection(frames, DetectionConfig{});
    EXPECT_NEAR(m.level[1].ap, 1.0, 1e-12);
    EXPECT_EQ(m.range[0][1].ap, 0.0);
    EXPECT_EQ(m.range[0][1].num_gt, 1U);
    EXPECT_EQ(m.range[1][1].num_gt, 0U);
}

}  // namespace
}  // namespace zopp::eval

namespace zopp::eval {
namespace {

TEST(Detection, DontCareGroundTruthAbsorbsItsPredictions) {
    std::vector<FrameBoxes> frames(1);
    frames[0].gt = {vehicle(10, 0, 0)};
    frames[0].pred = {vehicle(10, 0, 0, 0.9), vehicle(30, 5, 0, 0.95)};
    // Without don't-care boxes the second prediction is a false positive above the true one.
    EXPECT_NEAR(evaluate_detection(frames, DetectionConfig{}).level[1].ap, 0.5, 1e-12);
    frames[0].ignore = {vehicle(30, 5, 0)};
    EXPECT_NEAR(evaluate_detection(frames, DetectionConfig{}).level[1].ap, 1.0, 1e-12);
    EXPECT_EQ(ignorable_predictions(frames[0], 0.7), (std::vector<char>{0, 1}));
    // A prediction overlapping real ground truth is never ignorable.
    frames[0].ignore.push_back(vehicle(10, 0, 0));
    EXPECT_EQ(ignorable_predictions(frames[0], 0.7), (std::vector<char>{0, 1}));
}

}  // namespace
}  // namespace zopp::eval
