// SPDX-License-Identifier: MIT
#include "zopp/eval/box_errors.hpp"

#include <numbers>

#include <gtest/gtest.h>

namespace zopp::eval {
namespace {

EvalBox box(double x, double y, double length, double heading, double score = 1.0) {
    return {{{x, y, 0.8}, {length, 1.9, 1.6}, heading}, score, 1, 0};
}

TEST(BoxErrors, GreedyByScoreTakesTheNearestTruthWithinTwoMetres) {
    FrameBoxes frame;
    frame.gt = {box(10, 0, 4.5, 0.0), box(20, 0, 4.0, 0.0)};
    // The best-scored prediction takes the nearest truth; the next one is left with the other;
    // a third far from both matches nothing.
    frame.pred = {box(10.3, 0.4, 4.0, 0.1, 0.6), box(10.1, 0.0, 4.7, std::numbers::pi, 0.9),
                  box(50, 0, 4.0, 0.0, 0.8)};
    const std::vector<BoxError> errors = matched_box_errors({frame}, {});
    ASSERT_EQ(errors.size(), 1U);  // the 0.6 one is 9.7 m from the free truth: no match
    EXPECT_NEAR(errors[0].center_m, 0.1, 1e-12);
    EXPECT_NEAR(errors[0].length_m, 0.2, 1e-12);
    EXPECT_NEAR(errors[0].width_m, 0.0, 1e-12);
    EXPECT_NEAR(errors[0].yaw_rad, std::numbers::pi, 1e-12);
    frame.pred[0] = box(19.4, 0.8, 4.4, -0.25, 0.6);
    const std::vector<BoxError> two = matched_box_errors({frame}, {});
    ASSERT_EQ(two.size(), 2U);
    EXPECT_NEAR(two[1].center_m, 1.0, 1e-12);  // 0.6, 0.8 -> 1 m
    EXPECT_NEAR(two[1].length_m, 0.4, 1e-12);
    EXPECT_NEAR(two[1].yaw_rad, 0.25, 1e-12);
}

TEST(BoxErrors, HistogramBinsAreHalfOpenWithBelowAndAbove) {
    const Histogram h = histogram({-0.5, 0.0, 0.09, 0.1, 0.95, 1.0, 3.0}, 0.0, 0.1, 10);
    EXPECT_EQ(h.below, 1U);
    EXPECT_EQ(h.above, 2U);
    EXPECT_EQ(h.counts[0], 2U);
    EXPECT_EQ(h.counts[1], 1U);
    EXPECT_EQ(h.counts[9], 1U);
    EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
    EXPECT_DOUBLE_EQ(median({4, 1, 2, 3}), 2.5);
    EXPECT_DOUBLE_EQ(median({}), 0.0);
}

}  // namespace
}  // namespace zopp::eval
