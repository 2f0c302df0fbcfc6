// SPDX-License-Identifier: MIT
#include "zopp/eval/tracking.hpp"

#include <gtest/gtest.h>

namespace zopp::eval {
namespace {

EvalBox object(double x, double y, std::uint32_t id, double score = 1.0) {
    return {{{x, y, 0.8}, {4.5, 1.9, 1.6}, 0.0}, score, 1, id};
}

// Two cars driving side by side for 10 frames.
std::vector<FrameBoxes> two_cars(std::size_t frames = 10) {
    std::vector<FrameBoxes> sequence(frames);
    for (std::size_t f = 0; f < frames; ++f) {
        const double x = static_cast<double>(f);
        sequence[f].gt = {object(10 + x, 0, 1), object(10 + x, 4, 2)};
    }
    return sequence;
}

TEST(Tracking, PerfectTracksScoreOne) {
    std::vector<FrameBoxes> frames = two_cars();
    for (FrameBoxes& f : frames) {
        f.pred = f.gt;
        for (EvalBox& b : f.pred)
            b.track_id += 100;  // ids need not equal the ground truth's
    }
    const TrackingMetrics m = evaluate_tracking(frames, TrackingConfig{});
    EXPECT_DOUBLE_EQ(m.mota, 1.0);
    EXPECT_NEAR(m.motp, 1.0, 1e-12);
    EXPECT_NEAR(m.hota, 1.0, 1e-12);
    EXPECT_EQ(m.id_switches, 0U);
    EXPECT_EQ(m.num_gt, 20U);
}

TEST(Tracking, EmptyPredictions) {
    const TrackingMetrics m = evaluate_tracking(two_cars(), TrackingConfig{});
    EXPECT_DOUBLE_EQ(m.mota, 0.0);  // 1 - 20 misses / 20
    EXPECT_EQ(m.hota, 0.0);
    EXPECT_EQ(m.misses, 20U);
}

TEST(Tracking, IdSwitchIsCountedOnce) {
    // The predicted track of car 1 changes id at frame 5: one switch, MOTA = 1 - 1/20.
    std::vector<FrameBoxes> frames = two_cars();
    for (std::size_t f = 0; f < frames.size(); ++f) {
        frames[f].pred = frames[f].gt;
        frames[f].pred[0].track_id = f < 5 ? 7 : 8;
    }
    const TrackingMetrics m = evaluate_tracking(frames, TrackingConfig{});
    EXPECT_EQ(m.id_switches, 1U);
    EXPECT_NEAR(m.mota, 1.0 - 1.0 / 20.0, 1e-12);
    // HOTA: detection is perfect (DetA = 1); car 1's association is split 5/5 between two
    // tracks: its matches contribute 10 * (5 / 10) / 20, car 2's 10 * 1 / 20: AssA = 0.75.
    EXPECT_NEAR(m.deta, 1.0, 1e-12);
    EXPECT_NEAR(m.assa, 0.75, 1e-12);
    EXPECT_NEAR(m.hota, std::sqrt(0.75), 1e-12);
}

TEST(Tracking, BestScoreCutoffDropsLowScoreFalsePositives) {
    std::vector<FrameBoxes> frames = two_cars();
    for (FrameBoxes& f : frames) {
        f.pred = f.gt;
        f.pred.push_back(object(-30, 0, 50, 0.3));  // a ghost, every frame, low score
    }
    const TrackingMetrics m = evaluate_tracking(frames, TrackingConfig{});
    EXPECT_DOUBLE_EQ(m.mota, 1.0);
    EXPECT_GT(m.score_cutoff, 0.3);
    EXPECT_EQ(m.false_positives, 0U);
}

TEST(Tracking, ContinuityKeepsThePreviousMatch) {
    // Frame 1: track 7 sits on the object. Frame 2: track 8 overlaps better, but 7 still
    // overlaps above the threshold, so the match stays with 7 (no switch) and 8 is a FP.
    std::vector<FrameBoxes> frames(2);
    frames[0].gt = {object(10, 0, 1)};
    frames[0].pred = {object(10, 0, 7)};
    frames[1].gt = {object(10, 0, 1)};
    frames[1].pred = {object(10.5, 0, 7), object(10.05, 0, 8)};
    const TrackingMetrics m = evaluate_tracking(frames, TrackingConfig{});
    EXPECT_EQ(m.id_switches, 0U);
    EXPECT_EQ(m.false_positives, 1U);
}

}  // namespace
}  // namespace zopp::eval
