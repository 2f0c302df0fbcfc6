// SPDX-License-Identifier: MIT
// The cameras' field of view (the paper's dagger region) with known answers: one forward camera
// of 90 degrees horizontal field of view, 2 m up.
#include "zopp/eval/camera_fov.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace zopp::eval {
namespace {

core::CameraSensor forward_camera() {
    // OpenCV axes in the vehicle frame: camera z = vehicle x, camera x = -vehicle y, y = -z.
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    return {"FRONT", core::PinholeCamera(200, 100, {100.0, 100.0, 100.0, 50.0}),
            core::SE3(R, {0.0, 0.0, 2.0})};
}

core::Box3 box_at(double x, double y) {
    core::Box3 box;
    box.center = {x, y, 1.0};
    box.size = {4.0, 2.0, 1.5};
    return box;
}

TEST(CameraFov, CentreInFrontAndInsideTheImage) {
    const std::vector<core::CameraSensor> cameras{forward_camera()};
    EXPECT_TRUE(in_camera_fov(box_at(10.0, 0.0), cameras));
    EXPECT_TRUE(in_camera_fov(box_at(10.0, 9.0), cameras));    // 42 degrees left: inside 45
    EXPECT_FALSE(in_camera_fov(box_at(10.0, 11.0), cameras));  // 48 degrees: outside
    EXPECT_FALSE(in_camera_fov(box_at(-10.0, 0.0), cameras));  // behind
    EXPECT_FALSE(in_camera_fov(box_at(10.0, 0.0), {}));        // no camera sees anything
}

TEST(CameraFov, TracksKeepOnlyTheirBoxesInView) {
    const std::vector<core::CameraSensor> cameras{forward_camera()};
    core::Track passing{1, core::ClassId::kCar, core::MotionState::kDynamic, {}};
    passing.boxes.push_back({0, box_at(10.0, 0.0)});
    passing.boxes.push_back({1, box_at(-10.0, 0.0)});
    core::Track behind{2, core::ClassId::kCar, core::MotionState::kStatic, {}};
    behind.boxes.push_back({0, box_at(-5.0, 0.0)});
    const std::vector<core::Track> kept = tracks_in_camera_fov({passing, behind}, cameras);
    ASSERT_EQ(kept.size(), 1U);
    EXPECT_EQ(kept[0].id, 1U);
    ASSERT_EQ(kept[0].boxes.size(), 1U);
    EXPECT_EQ(kept[0].boxes[0].frame, 0U);
}

}  // namespace
}  // namespace zopp::eval
