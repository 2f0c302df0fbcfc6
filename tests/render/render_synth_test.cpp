// SPDX-License-Identifier: MIT
// The renderer against the synthetic world: every object's camera mask lies inside its box as
// the renderer projects it (with the calibrated distortion), and the drawn box lands there.
#include <gtest/gtest.h>

#include "zopp/render/camera_view.hpp"
#include "zopp/synth/frame.hpp"
#include "zopp/synth/world.hpp"

namespace zopp::render {
namespace {

TEST(RenderOnSynth, ProjectedBoxesEncloseTheirMasks) {
    synth::Scenario scenario;
    scenario.frames = 2;
    const synth::World world = synth::generate_world(scenario, 3);
    const synth::SynthFrame frame =
        synth::generate_frame(world, 1, synth::camera_ray_tables(world));
    std::size_t checked = 0;
    for (std::size_t c = 0; c < world.sensors.cameras.size(); ++c) {
        const core::CameraSensor& camera = world.sensors.cameras[c];
        const int w = camera.model.width_px();
        const int h = camera.model.height_px();
        const std::vector<std::uint16_t>& instance = frame.views[c].instance;
        const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
        for (const synth::FrameBox& box : frame.boxes) {
            std::size_t mask_pixels = 0;
            for (const auto id : instance)
                mask_pixels += id == box.track_id ? 1U : 0U;
            if (mask_pixels < 60) continue;
            // The projected box outline: its 12 edges as the renderer projects them.
            double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
            bool behind = false;
            for (const Eigen::Vector3d& corner : core::box_corners(box.box)) {
                const auto pixel = camera.model.project(T_camera_vehicle * corner);
                if (!pixel) {
                    behind = true;
                    break;
                }
                u_min = std::min(u_min, pixel->x());
                u_max = std::max(u_max, pixel->x());
                v_min = std::min(v_min, pixel->y());
                v_max = std::max(v_max, pixel->y());
            }
            if (behind) continue;
            std::size_t inside = 0;
            for (int v = 0; v < h; ++v) {
                for (int u = 0; u < w; ++u) {
                    if (instance[static_cast<std::size_t>(v * w + u)] != box.track_id) continue;
                    inside += u >= u_min - 2 && u <= u_max + 2 && v >= v_min - 2 && v <= v_max + 2
                                  ? 1U
                                  : 0U;
                }
            }
            EXPECT_GE(static_cast<double>(inside), 0.99 * static_cast<double>(mask_pixels))
                << camera.name << " track " << box.track_id;
            // The drawn box is not empty and touches the mask's neighbourhood.
            CameraOverlay overlay;
            overlay.boxes.push_back({box.box, {255, 255, 255}, ""});
            const core::Image8 black{
                w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w * h * 3), 0)};
            const core::Image8 drawn = draw_camera_view(black, camera, overlay);
            std::size_t near_mask = 0;
            for (int v = 2; v < h - 2; ++v) {
                for (int u = 2; u < w - 2; ++u) {
                    if (drawn.pixels[3 * static_cast<std::size_t>(v * w + u)] < 40) continue;
                    bool near = false;
                    for (int dv = -2; dv <= 2 && !near; ++dv) {
                        for (int du = -2; du <= 2 && !near; ++du) {
                            near = instance[static_cast<std::size_t>((v + dv) * w + u + du)] ==
                                   box.track_id;
                        }
                    }
                    near_mask += near ? 1U : 0U;
                }
            }
            EXPECT_GT(near_mask, 10U) << camera.name << " track " << box.track_id;
            ++checked;
        }
    }
    EXPECT_GE(checked, 10U);
}

}  // namespace
}  // namespace zopp::render
