// SPDX-License-Identifier: MIT
// Bird's-eye view of one frame in its vehicle frame: +x (forward) points up the image, +y
// (left) to the left; points coloured, boxes as footprints with a heading tick and their id,
// and track trails (past centres, already expressed in this frame's vehicle frame).
#pragma once

#include <string>
#include <vector>

#include "zopp/core/image.hpp"
#include "zopp/render/camera_view.hpp"

namespace zopp::render {

struct BevConfig {
    double range_m = 50.0;  ///< half extent: the view covers [-range, range]^2
    double pixels_per_m = 8.0;
};

struct Trail {
    std::vector<Eigen::Vector2d> xy_vehicle;  ///< oldest first
    Rgb color;
};

struct BevOverlay {
    std::vector<ColoredPoint> points;
    std::vector<LabeledBox> boxes;
    std::vector<Trail> trails;
    std::string title;
};

[[nodiscard]] core::Image8 draw_bev(const BevOverlay& overlay, const BevConfig& config = {});

/// The BEV pixel of a vehicle-frame point (for tests and for callers adding marks).
[[nodiscard]] Eigen::Vector2d bev_pixel(const Eigen::Vector2d& xy_vehicle, const BevConfig& config);

}  // namespace zopp::render
