// SPDX-License-Identifier: MIT
// track.<group>.motion_accuracy: known answers on hand-made frames.
#include "zopp/eval/motion_accuracy.hpp"

#include <gtest/gtest.h>

namespace zopp::eval {
namespace {

EvalBox box_at(double x, double y, std::uint32_t id) {
    EvalBox b;
    b.box.center = {x, y, 1.0};
    b.box.size = {4.5, 1.9, 1.6};
    b.track_id = id;
    return b;
}

TEST(MotionAccuracy, MatchedTracksByMajorityOfFrames) {
    std::vector<FrameBoxes> frames(4);
    for (std::size_t f = 0; f < 4; ++f) {
        const double x = static_cast<double>(f);
        frames[f].gt = {box_at(10.0, 0.0, 1), box_at(20.0 + x, 5.0, 2), box_at(40.0, 0.0, 3)};
        // Track 11 follows gt 1; gt 2 is followed by 12 in three frames and 13 in one; nothing
        // comes within 2 m of gt 3 (a prediction 2.5 m away does not match).
        frames[f].pred = {box_at(10.3, 0.0, 11), box_at(20.0 + x + 0.5, 5.0, f == 0 ? 13 : 12),
                          box_at(42.5, 0.0, 14)};
    }
    const std::map<std::uint32_t, core::MotionState> gt{{1, core::MotionState::kStatic},
                                                        {2, core::MotionState::kDynamic},
                                                        {3, core::MotionState::kStatic}};
    std::map<std::uint32_t, core::MotionState> pred{{11, core::MotionState::kStatic},
                                                    {12, core::MotionState::kStatic},
                                                    {13, core::MotionState::kDynamic},
                                                    {14, core::MotionState::kStatic}};
    MotionAccuracy m = evaluate_motion_accuracy(frames, gt, pred);
    EXPECT_EQ(m.matched_tracks, 2U);
    EXPECT_EQ(m.correct, 1U);  // 12 (the majority match of gt 2) says static: wrong
    EXPECT_DOUBLE_EQ(m.accuracy, 0.5);
    pred[12] = core::MotionState::kDynamic;
    m = evaluate_motion_accuracy(frames, gt, pred);
    EXPECT_DOUBLE_EQ(m.accuracy, 1.0);
    EXPECT_EQ(evaluate_motion_accuracy({}, gt, pred).matched_tracks, 0U);
}

}  // namespace
}  // namespace zopp::eval
