// SPDX-License-Identifier: MIT
// Camera rendering: one ray per pixel through core::PinholeCamera::unproject (so the images and
// masks follow the calibrated distortion exactly), Lambertian shading under a sun, value-noise
// texture, a few surface patterns (windows, paving, leaves), haze, sky and sensor noise. Because
// image and masks come from the same ray, every mask pixel is exactly what the image shows.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/image.hpp"
#include "zopp/synth/scene.hpp"

namespace zopp::synth {

/// Unit ray directions, camera frame, for every pixel (row-major): computed once per sequence.
[[nodiscard]] std::vector<Eigen::Vector3f> pixel_rays(const core::PinholeCamera& camera);

struct CameraView {
    core::Image8 rgb;
    std::vector<std::uint16_t> instance;  ///< per pixel: the track id of a thing, 0 otherwise
    std::vector<std::uint8_t> semantic;   ///< per pixel: class id, 0 = sky
    std::vector<float> range_m;           ///< per pixel: distance along the ray, inf for sky
};

/// Renders camera `camera` (index into world.sensors.cameras) at the scene's frame.
[[nodiscard]] CameraView render_camera(const Scene& scene,
                                       std::size_t camera,
                                       const std::vector<Eigen::Vector3f>& rays);

}  // namespace zopp::synth
