// SPDX-License-Identifier: MIT
// The test vectors of waymo-open-dataset metrics/mot_test.cc (the four cases of the CLEAR MOT
// paper's Figure 2, plus Waymo's ground-truth eviction cases) and tracking_metrics_test.cc
// (OneShard), rebuilt on zopp's types. Waymo's BuildObject(id, iou, x) is a box at (x, 0, 0),
// 100 * iou long, 1 wide and 1 high: against a ground truth of length 100 at the same centre
// its IoU is exactly iou. Its default test config matches at IoU 0.5.
#include <gtest/gtest.h>

#include "zopp/eval/tracking.hpp"

namespace zopp::eval {
namespace {

constexpr double kThreshold = 0.5;

EvalBox object(std::uint32_t id, double iou, double x, double score = 1.0) {
    return {{{x, 0.0, 0.0}, {100.0 * iou, 1.0, 1.0}, 0.0}, score, 1, id};
}

// Ids: ground truth o1..o3 = 1..3, hypotheses h1..h3 = 11..13.
constexpr std::uint32_t o1 = 1, o2 = 2, o3 = 3, h1 = 11, h2 = 12, h3 = 13;

double matching_cost(const ClearCounts& c) {
    return static_cast<double>(c.matches) - c.iou_sum;
}

TEST(WaymoMot, MissAndFalsePositive) {
    const std::vector<FrameBoxes> frames{{{object(o1, 1.0, 0)}, {object(h1, 0.8, 0)}},
                                         {{object(o1, 1.0, 0)}, {object(h1, 0.6, 0)}},
                                         {{object(o1, 1.0, 0)}, {object(h1, 0.4, 0)}}};
    const ClearCounts m = clear_mot(frames, kThreshold, 0.0);
    EXPECT_EQ(m.false_positives, 1U);
    EXPECT_EQ(m.misses, 1U);
    EXPECT_EQ(m.switches, 0U);
    EXPECT_EQ(m.matches, 2U);
    EXPECT_NEAR(matching_cost(m), 0.2 + 0.4, 1e-6);
}

TEST(WaymoMot, Mismatch) {
    std::vector<FrameBoxes> frames;
    const std::vector<EvalBox> hypotheses{object(h1, 0.8, 0), object(h2, 0.8, 200),
                                          object(h3, 0.8, 400)};
    for (int i = 0; i < 3; ++i) {
        frames.push_back({{object(o1, 1, 0), object(o2, 1, 200), object(o3, 1, 400)}, hypotheses});
    }
    for (int i = 0; i < 2; ++i) {  // h1, h2 switch at t3
        frames.push_back({{object(o1, 1, 200), object(o2, 1, 0), object(o3, 1, 400)}, hypotheses});
    }
    for (int i = 0; i < 3; ++i) {  // h2, h3 switch at t5
        frames.push_back({{object(o1, 1, 200), object(o2, 1, 400), object(o3, 1, 0)}, hypotheses});
    }
    const ClearCounts m = clear_mot(frames, kThreshold, 0.0);
    EXPECT_EQ(m.false_positives, 0U);
    EXPECT_EQ(m.misses, 0U);
    EXPECT_EQ(m.switches, 2U * 2U);  // a switch causes 2 mismatches
    EXPECT_EQ(m.matches, 8U * 3U);
    EXPECT_NEAR(matching_cost(m), 0.2 * 8 * 3, 1e-6);
}

TEST(WaymoMot, SequenceLevelBestIsNotIdeal) {
    for (const int switch_at : {2, 4}) {  // Case 1 and Case 2
        std::vector<FrameBoxes> frames;
        for (int t = 0; t < 9; ++t) {
            frames.push_back({{object(o1, 1, 0)}, {object(t < switch_at ? h1 : h2, 0.8, 0)}});
        }
        const ClearCounts m = clear_mot(frames, kThreshold, 0.0);
        EXPECT_EQ(m.false_positives, 0U);
        EXPECT_EQ(m.misses, 0U);
        EXPECT_EQ(m.switches, 1U);
        EXPECT_EQ(m.matches, 9U);
        EXPECT_NEAR(matching_cost(m), 0.2 * 9, 1e-6);
    }
}

TEST(WaymoMot, CorrectReinitialization) {
    const std::vector<FrameBoxes> frames{
        {{object(o1, 1, 0)}, {object(h1, 0.8, 0)}},
        {{object(o1, 1, 0)}, {}},
        {{object(o1, 1, 0)}, {object(h1, 0.8, 0), object(h2, 0.9, 0)}}};
    const ClearCounts m = clear_mot(frames, kThreshold, 0.0);
    EXPECT_EQ(m.false_positives, 1U);  // h2: o1 stays with h1 although h2 overlaps more
    EXPECT_EQ(m.misses, 1U);
    EXPECT_EQ(m.switches, 0U);
    EXPECT_EQ(m.matches, 2U);
    EXPECT_NEAR(matching_cost(m), 0.2 * 2, 1e-6);
}

TEST(WaymoMot, MismatchGtEviction) {
    // t0: o1->h1, o2->h2; t1: o1->h2 and o2 gone: two mismatches.
    const std::vector<FrameBoxes> frames{
        {{object(o1, 1, 0), object(o2, 1, 200)}, {object(h1, 0.8, 0), object(h2, 0.8, 200)}},
        {{object(o1, 1, 0)}, {object(h2, 0.8, 0)}}};
    const ClearCounts m = clear_mot(frames, kThreshold, 0.0);
    EXPECT_EQ(m.false_positives, 0U);
    EXPECT_EQ(m.misses, 0U);
    EXPECT_EQ(m.switches, 2U);
    EXPECT_EQ(m.matches, 3U);
    EXPECT_NEAR(matching_cost(m), 0.2 * 3, 1e-6);
}

TEST(WaymoMot, MismatchMissGtEviction) {
    // t0: o1->h1, o2->h2; t1: o1->h2 and o2 present but missed: one mismatch, one miss.
    const std::vector<FrameBoxes> frames{
        {{object(o1, 1, 0), object(o2, 1, 200)}, {object(h1, 0.8, 0), object(h2, 0.8, 200)}},
        {{object(o1, 1, 0), object(o2, 1, 200)}, {object(h2, 0.8, 0)}}};
    const ClearCounts m = clear_mot(frames, kThreshold, 0.0);
    EXPECT_EQ(m.false_positives, 0U);
    EXPECT_EQ(m.misses, 1U);
    EXPECT_EQ(m.switches, 1U);
    EXPECT_EQ(m.matches, 3U);
}

TEST(WaymoTrackingMetrics, OneShard) {
    const std::vector<FrameBoxes> frames{
        {{object(o1, 1, 0), object(o2, 1, 200)},
         {object(h1, 0.9, 0, 0.6), object(h2, 0.9, 200, 0.7)}},
        {{object(o1, 1, 0), object(o2, 1, 200)}, {object(h2, 0.9, 0, 0.7)}}};
    for (int i = 0; i <= 6; ++i) {
        const ClearCounts m = clear_mot(frames, kThreshold, i / 10.0);  // 0.1 * 6 > 0.6
        EXPECT_EQ(m.misses, 1U) << i;
        EXPECT_EQ(m.switches, 1U) << i;
        EXPECT_EQ(m.false_positives, 0U);
        EXPECT_EQ(m.matches, 3U);
        EXPECT_NEAR(matching_cost(m), 0.1 * 3, 1e-6);
    }
    const ClearCounts at_07 = clear_mot(frames, kThreshold, 0.7);
    EXPECT_EQ(at_07.misses, 2U);
    EXPECT_EQ(at_07.switches, 0U);  // o2, matched to h2 at t0, is still present at t1
    EXPECT_EQ(at_07.matches, 2U);
    for (const double cutoff : {0.8, 0.9}) {
        const ClearCounts m = clear_mot(frames, kThreshold, cutoff);
        EXPECT_EQ(m.misses, 4U);
        EXPECT_EQ(m.matches, 0U);
    }
    // MOTA 0.5 at cut-offs 0.0..0.7: the lowest wins; Waymo's MOTP 0.1 is our 1 - 0.9.
    const TrackingMetrics metrics = evaluate_tracking(frames, {kThreshold, 101});
    EXPECT_NEAR(metrics.score_cutoff, 0.0, 1e-12);
    EXPECT_NEAR(metrics.mota, 0.5, 1e-12);
    EXPECT_NEAR(metrics.motp, 0.9, 1e-6);
    EXPECT_EQ(metrics.num_gt, 4U);
}

}  // namespace
}  // namespace zopp::eval
