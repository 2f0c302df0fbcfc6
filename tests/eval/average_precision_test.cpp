// SPDX-License-Identifier: MIT
// Test vectors of waymo-open-dataset metrics/metrics_utils_test.cc (ComputeMeanAveragePrecision)
// and of nuscenes-devkit eval/detection/tests/test_algo.py (calc_ap through accumulate).
#include "zopp/eval/average_precision.hpp"

#include <gtest/gtest.h>

#include "zopp/eval/distance_detection.hpp"

namespace zopp::eval {
namespace {

TEST(WaymoAp, PublishedVectors) {
    EXPECT_NEAR(waymo_average_precision({0.1}, {0.2}, 0.05), 0.02, 1e-12);
    EXPECT_NEAR(waymo_average_precision({0.1, 0.05}, {0.2, 1.0}, 0.05),
                0.05 * 0.8 + 0.1 * 0.2 + 0.05 * 0.5 * 0.05, 1e-12);
    EXPECT_NEAR(waymo_average_precision({0.1, 0.05}, {0.2, 1.0}, 1.0), 0.08, 1e-12);
    EXPECT_NEAR(waymo_average_precision({0.1, 0.0, 0.05}, {0.2, 0.4, 1.0}, 0.05), 0.06125, 1e-12);
}

TEST(WaymoAp, PerfectAndEmpty) {
    EXPECT_NEAR(waymo_average_precision({1.0, 1.0}, {1.0, 0.0}), 1.0, 1e-12);
    EXPECT_NEAR(waymo_average_precision({1.0}, {0.0}), 0.0, 1e-12);
}

TEST(NumpyInterp, RightZero) {
    const std::vector<double> xp{0.0, 0.5, 0.5, 1.0};
    const std::vector<double> fp{1.0, 0.8, 0.6, 0.2};
    EXPECT_DOUBLE_EQ(interp_right_zero(-1.0, xp, fp), 1.0);
    EXPECT_DOUBLE_EQ(interp_right_zero(0.25, xp, fp), 0.9);
    EXPECT_DOUBLE_EQ(interp_right_zero(0.75, xp, fp), 0.4);
    EXPECT_DOUBLE_EQ(interp_right_zero(1.0, xp, fp), 0.2);
    EXPECT_DOUBLE_EQ(interp_right_zero(1.5, xp, fp), 0.0);
}

// The cars of nuScenes' TestAPSimple: unit boxes at (1, 1) with score 1 and (3, 3) with 0.7.
EvalBox car(double x, double y, double score) {
    return {{{x, y, 1.0}, {1, 1, 1}, 0.0}, score, 1, 0};
}

double nuscenes_ap(const std::vector<FrameBoxes>& frames) {
    DistanceConfig config;
    config.thresholds_m = {2.0};
    return evaluate_distance_detection(frames, config).ap[0];
}

TEST(NuscenesAp, PublishedVectors) {
    const EvalBox car1 = car(1, 1, 1.0);
    const EvalBox car2 = car(3, 3, 0.7);
    // The reference asserts each value to 0.01 ("the curve is quantised into 100 bins").
    EXPECT_NEAR(nuscenes_ap({{{car1}, {car1}}}), 1.0, 1e-12);
    EXPECT_NEAR(nuscenes_ap({{{car1, car2}, {car1}}}), 0.4 / 0.9, 1e-12);
    // A lower-scored FP: 1.0 to the reference's 0.01; exactly, np.interp gives the last recall
    // point (r = 1) the final precision 0.5, so 89 points at 0.9 and one at 0.4 over 90.
    EXPECT_NEAR(nuscenes_ap({{{car1}, {car1, car2}}}), 1.0, 0.01);
    EXPECT_NEAR(nuscenes_ap({{{car1}, {car1, car2}}}), (89 * 0.9 + 0.4) / 90 / 0.9, 1e-12);
    // An FP scoring above the TP: the reference target is ((0.8 * 0.4) / 2) / (0.9 * 0.9) to
    // 0.01; the exact value of the 101-point curve is 0.2.
    EXPECT_NEAR(nuscenes_ap({{{car2}, {car1, car2}}}), (0.8 * 0.4 / 2) / (0.9 * 0.9), 0.01);
    EXPECT_NEAR(nuscenes_ap({{{car2}, {car1, car2}}}), 0.2, 1e-12);
    // Two samples.
    EXPECT_NEAR(nuscenes_ap({{{car1}, {car1}}, {{car2}, {car2}}}), 1.0, 1e-12);
    EXPECT_NEAR(nuscenes_ap({{{car1}, {car1}}, {{car2}, {}}}), 0.4 / 0.9, 1e-12);
    // No data.
    EXPECT_EQ(nuscenes_ap({{{}, {car1}}}), 0.0);
    EXPECT_EQ(nuscenes_ap({{{car1}, {}}}), 0.0);
    EXPECT_EQ(nuscenes_ap({{{}, {}}}), 0.0);
}

TEST(DistanceDetection, ThresholdsAndRecall) {
    // Prediction 1.5 m from its object: matched at 2 and 4 m, missed at 0.5 and 1 m.
    const std::vector<FrameBoxes> frames{{{car(0, 0, 1)}, {car(1.5, 0, 0.9)}}};
    const DistanceMetrics m = evaluate_distance_detection(frames, DistanceConfig{});
    EXPECT_EQ(m.recall, (std::vector<double>{0.0, 0.0, 1.0, 1.0}));
    EXPECT_EQ(m.ap[0], 0.0);
    EXPECT_NEAR(m.ap[2], 1.0, 1e-12);
    EXPECT_NEAR(m.mean_ap, 0.5, 1e-12);
    EXPECT_NEAR(m.mean_recall, 0.5, 1e-12);
}

}  // namespace
}  // namespace zopp::eval
