// SPDX-License-Identifier: MIT
#include "zopp/eval/segmentation.hpp"

#include <gtest/gtest.h>

#include "zopp/eval/occupancy_metrics.hpp"

namespace zopp::eval {
namespace {

core::PointLabel label(core::ClassId c) {
    return {static_cast<std::uint16_t>(c), 0, 0};
}

TEST(Segmentation, IouPerClassAndMean) {
    using core::ClassId;
    // car: 3 GT points, 2 predicted car, 1 predicted road; road: 2 GT, both road; one
    // unlabeled GT point predicted car (ignored); one car GT predicted unlabeled (a miss).
    const std::vector<core::PointLabel> gt{label(ClassId::kCar),  label(ClassId::kCar),
                                           label(ClassId::kCar),  label(ClassId::kRoad),
                                           label(ClassId::kRoad), label(ClassId::kUnlabeled),
                                           label(ClassId::kCar)};
    const std::vector<core::PointLabel> pred{label(ClassId::kCar),      label(ClassId::kCar),
                                             label(ClassId::kRoad),     label(ClassId::kRoad),
                                             label(ClassId::kRoad),     label(ClassId::kCar),
                                             label(ClassId::kUnlabeled)};
    ConfusionMatrix confusion;
    accumulate_segmentation(gt, pred, {}, confusion);
    const SegmentationMetrics m = segmentation_metrics(confusion);
    EXPECT_NEAR(m.per_class[1].iou, 2.0 / 4.0, 1e-12);   // TP 2, FN 2 (road, unlabeled), FP 0
    EXPECT_NEAR(m.per_class[18].iou, 2.0 / 3.0, 1e-12);  // TP 2, FP 1
    EXPECT_FALSE(m.per_class[7].present);
    EXPECT_NEAR(m.miou, (0.5 + 2.0 / 3.0) / 2.0, 1e-12);
    EXPECT_EQ(m.num_points, 6U);
    // Restricting to a scope (the camera field of view) drops the rest.
    ConfusionMatrix scoped;
    const std::vector<std::uint8_t> in_view{1, 1, 0, 1, 1, 0, 0};
    accumulate_segmentation(gt, pred, in_view, scoped);
    EXPECT_NEAR(segmentation_metrics(scoped).miou, 1.0, 1e-12);
}

TEST(Occupancy, CameraMaskFreeExcludedAndFlow) {
    core::GridSpec spec;
    spec.min_m = {0, 0, 0};
    spec.max_m = {0.8, 0.8, 0.4};  // 2 x 2 x 1
    core::OccupancyGrid gt = core::OccupancyGrid::empty(spec);
    core::OccupancyGrid pred = core::OccupancyGrid::empty(spec);
    std::fill(gt.mask_camera.begin(), gt.mask_camera.end(), 1);
    gt.mask_camera[3] = 0;  // out of view: never scored
    gt.semantics = {1, 1, 0, 18};
    pred.semantics = {1, 0, 1, 1};
    gt.flow = {2.0F, 0.0F, 1.0F, 1.0F, 0.0F, 0.0F, 0.0F, 0.0F};
    pred.flow = {2.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 5.0F, 5.0F};
    OccupancyAccumulator accumulator;
    accumulate_occupancy(gt, pred, accumulator);
    const OccupancyMetrics m = occupancy_metrics(accumulator);
    // car: TP 1 (voxel 0), FN 1 (voxel 1 predicted free), FP 1 (voxel 2): 1/3.
    EXPECT_NEAR(m.per_class[1].iou, 1.0 / 3.0, 1e-12);
    EXPECT_FALSE(m.per_class[18].present);  // road only outside the camera mask
    EXPECT_NEAR(m.miou, 1.0 / 3.0, 1e-12);  // free is not averaged
    // Moving GT voxels in view: 0 (error 0) and 1 (error sqrt 2).
    EXPECT_EQ(m.flow_voxels, 2U);
    EXPECT_NEAR(m.flow_epe, std::sqrt(2.0) / 2.0, 1e-6);
}

}  // namespace
}  // namespace zopp::eval

namespace zopp::eval {
namespace {

// waymo-open-dataset metrics/segmentation_metrics_test.cc (classes car and pedestrian).
double waymo_case(const std::vector<core::ClassId>& gt_classes,
                  const std::vector<core::ClassId>& pred_classes,
                  double* car_iou,
                  double* pedestrian_iou) {
    std::vector<core::PointLabel> gt;
    std::vector<core::PointLabel> pred;
    for (const core::ClassId c : gt_classes)
        gt.push_back(label(c));
    for (const core::ClassId c : pred_classes)
        pred.push_back(label(c));
    ConfusionMatrix confusion;
    accumulate_segmentation(gt, pred, {}, confusion);
    const SegmentationMetrics m = segmentation_metrics(confusion);
    *car_iou = m.per_class[1].present ? m.per_class[1].iou : -1.0;
    *pedestrian_iou = m.per_class[7].present ? m.per_class[7].iou : -1.0;
    return m.miou;
}

TEST(Segmentation, WaymoVectors) {
    using core::ClassId;
    constexpr ClassId car = ClassId::kCar, ped = ClassId::kPedestrian, undef = ClassId::kUnlabeled;
    double car_iou = 0.0;
    double ped_iou = 0.0;
    EXPECT_NEAR(waymo_case({car, car, car, ped}, {car, car, car, ped}, &car_iou, &ped_iou), 1.0,
                1e-4);
    EXPECT_NEAR(waymo_case({car, car, car, ped}, {car, ped, car, ped}, &car_iou, &ped_iou), 0.5833,
                1e-4);
    EXPECT_NEAR(car_iou, 0.6666, 1e-4);
    EXPECT_NEAR(ped_iou, 0.5, 1e-4);
    // Ground truth outside the evaluated classes is ignored: Waymo scores the absent pedestrian
    // class 1.0, zopp leaves it out; the mean is 1.0 either way.
    EXPECT_NEAR(waymo_case({car, car, car, undef}, {car, car, car, ped}, &car_iou, &ped_iou), 1.0,
                1e-4);
    EXPECT_NEAR(car_iou, 1.0, 1e-4);
    EXPECT_EQ(ped_iou, -1.0);
    // A labeled point predicted as an unevaluated class is a miss.
    EXPECT_NEAR(waymo_case({car, car, car, ped}, {car, car, car, undef}, &car_iou, &ped_iou), 0.5,
                1e-4);
    EXPECT_NEAR(ped_iou, 0.0, 1e-4);
}

}  // namespace
}  // namespace zopp::eval
