// SPDX-License-Identifier: MIT
// Between zopp's RGB Image8 and OpenCV's BGR matrices (internal to the render library).
#pragma once

#include <opencv2/core.hpp>

#include "zopp/core/image.hpp"
#include "zopp/render/palette.hpp"

namespace zopp::render {

[[nodiscard]] cv::Mat image_to_bgr(const core::Image8& image);
[[nodiscard]] core::Image8 bgr_to_image(const cv::Mat& bgr_image);
[[nodiscard]] inline cv::Scalar bgr(const Rgb& c) {
    return {static_cast<double>(c[2]), static_cast<double>(c[1]), static_cast<double>(c[0])};
}

/// Images side by side (equal heights: shorter ones are padded at the bottom).
[[nodiscard]] core::Image8 side_by_side(const std::vector<core::Image8>& images);
/// Images stacked vertically (equal widths: narrower ones are padded on the right).
[[nodiscard]] core::Image8 stacked(const std::vector<core::Image8>& images);

}  // namespace zopp::render
