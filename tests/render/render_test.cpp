// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "support/test_sequence.hpp"
#include "zopp/render/bev_view.hpp"
#include "zopp/render/camera_view.hpp"
#include "zopp/render/occupancy_view.hpp"

namespace zopp::render {
namespace {

// A ray-box test in the box frame (slab method): does the pixel's ray hit the box?
bool ray_hits(const core::Box3& box,
              const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction) {
    const core::SE3 T_box_vehicle = box.pose().inverse();
    const Eigen::Vector3d o = T_box_vehicle * origin;
    const Eigen::Vector3d d = T_box_vehicle.rotation() * direction;
    double t_near = 0.0;
    double t_far = 1e9;
    for (int a = 0; a < 3; ++a) {
        const double half = 0.5 * box.size[a];
        if (std::abs(d[a]) < 1e-12) {
            if (std::abs(o[a]) > half) return false;
            continue;
        }
        double t0 = (-half - o[a]) / d[a];
        double t1 = (half - o[a]) / d[a];
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
    }
    return t_near <= t_far;
}

TEST(CameraView, ProjectedBoxLandsOnTheObjectsMask) {
    const core::SequenceInfo info = test::test_sequence_info(1);
    for (const core::CameraSensor& camera : info.cameras) {  // pinhole and distorted
        const int w = camera.model.width_px();
        const int h = camera.model.height_px();
        // A car 9 m ahead of the camera, yawed, in the vehicle frame.
        const Eigen::Vector3d ahead = camera.T_vehicle_camera * Eigen::Vector3d(0.0, 0.3, 9.0);
        const core::Box3 box{{ahead.x(), ahead.y(), 0.8}, {4.5, 1.9, 1.6}, 0.6};
        // Its mask, by casting every pixel's ray (the ground truth a renderer would make).
        IdMask mask{w, h, std::vector<std::uint16_t>(static_cast<std::size_t>(w * h), 0)};
        const Eigen::Vector3d origin = camera.T_vehicle_camera.translation();
        for (int v = 0; v < h; ++v) {
            for (int u = 0; u < w; ++u) {
                const Eigen::Vector3d ray_camera = camera.model.unproject({u, v}, 1.0);
                const Eigen::Vector3d direction = camera.T_vehicle_camera.rotation() * ray_camera;
                if (ray_hits(box, origin, direction))
                    mask.ids[static_cast<std::size_t>(v * w + u)] = 7;
            }
        }
        std::size_t mask_pixels = 0;
        for (const auto id : mask.ids)
            mask_pixels += id != 0 ? 1U : 0U;
        ASSERT_GT(mask_pixels, 50U) << camera.name;
        const core::Image8 blank{w, h, 3,
                                 std::vector<std::uint8_t>(static_cast<std::size_t>(w * h * 3), 0)};
        CameraOverlay overlay;
        overlay.boxes.push_back({box, {255, 255, 255}, ""});
        const core::Image8 drawn = draw_camera_view(blank, camera, overlay);
        // Every drawn pixel lies on the mask or within 2 px of it (anti-aliased lines, and the
        // 2 px heading bar on a silhouette edge).
        std::size_t drawn_pixels = 0;
        std::size_t off_mask = 0;
        for (int v = 0; v < h; ++v) {
            for (int u = 0; u < w; ++u) {
                const std::size_t i = static_cast<std::size_t>(v * w + u);
                if (drawn.pixels[3 * i] < 40) continue;  // faint anti-aliasing fringe
                ++drawn_pixels;
                bool near = false;
                for (int dv = -2; dv <= 2 && !near; ++dv) {
                    for (int du = -2; du <= 2 && !near; ++du) {
                        const int uu = u + du;
                        const int vv = v + dv;
                        near = uu >= 0 && vv >= 0 && uu < w && vv < h &&
                               mask.ids[static_cast<std::size_t>(vv * w + uu)] != 0;
                    }
                }
                off_mask += near ? 0U : 1U;
            }
        }
        EXPECT_GT(drawn_pixels, 30U) << camera.name;
        EXPECT_EQ(off_mask, 0U) << camera.name << ": " << off_mask << " of " << drawn_pixels;
    }
}

TEST(CameraView, SegmentBehindTheCameraIsNotDrawn) {
    const core::CameraSensor camera = test::test_sequence_info(1).cameras[0];
    const Eigen::Vector3d behind_a = camera.T_vehicle_camera * Eigen::Vector3d(0, 0, -5);
    const Eigen::Vector3d behind_b = camera.T_vehicle_camera * Eigen::Vector3d(1, 0, -2);
    EXPECT_TRUE(project_segment(camera, behind_a, behind_b).empty());
    const Eigen::Vector3d front = camera.T_vehicle_camera * Eigen::Vector3d(0, 0, 5);
    const auto clipped = project_segment(camera, behind_a, front);
    ASSERT_FALSE(clipped.empty());
    EXPECT_NEAR(clipped.back().x(), camera.model.intrinsics().cx, 1e-6);  // the optical axis
}

TEST(BevView, ForwardIsUpAndNotBlank) {
    BevConfig config;
    EXPECT_TRUE(bev_pixel({0, 0}, config).isApprox(Eigen::Vector2d(400, 400)));
    EXPECT_TRUE(bev_pixel({10, 0}, config).isApprox(Eigen::Vector2d(400, 320)));  // ahead: up
    EXPECT_TRUE(bev_pixel({0, 10}, config).isApprox(Eigen::Vector2d(320, 400)));  // left: left
    BevOverlay overlay;
    overlay.boxes.push_back({{{12, -3, 0.8}, {4.5, 1.9, 1.6}, 0.3}, {0, 255, 0}, "car 3"});
    const core::Image8 image = draw_bev(overlay, config);
    std::size_t green = 0;
    for (std::size_t i = 0; i < image.pixels.size(); i += 3)
        green += image.pixels[i + 1] > 200 && image.pixels[i] < 80;
    EXPECT_GT(green, 50U);
}

TEST(OccupancyView, ColumnsShowTheTopClass) {
    core::GridSpec spec;
    spec.min_m = {0, 0, 0};
    spec.max_m = {0.8, 0.8, 0.8};
    core::OccupancyGrid grid = core::OccupancyGrid::empty(spec);
    grid.semantics[grid.index(0, 0, 0)] = static_cast<std::uint8_t>(core::ClassId::kRoad);
    grid.semantics[grid.index(0, 0, 1)] = static_cast<std::uint8_t>(core::ClassId::kCar);
    grid.mask_camera[grid.index(0, 0, 1)] = 1;
    const core::Image8 image = draw_occupancy_top_down(grid, 1);
    ASSERT_EQ(image.width_px, 2);
    // Voxel (0, 0) is drawn at the bottom-right (x up, y left): the car's colour.
    const std::size_t i = 3 * (1 * 2 + 1);
    const Rgb car = class_color(core::ClassId::kCar);
    EXPECT_EQ(image.pixels[i], car[0]);
    EXPECT_EQ(image.pixels[i + 2], car[2]);
}

}  // namespace
}  // namespace zopp::render
