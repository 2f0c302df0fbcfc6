// SPDX-License-Identifier: MIT
// A camera image with what zopp knows drawn on it: mask outlines in their id colour, LiDAR
// points, and 3D boxes projected through the calibrated model (distortion included: edges are
// drawn as projected polylines, so they bend with the lens).
#pragma once

#include <string>
#include <vector>

#include "zopp/core/box.hpp"
#include "zopp/core/image.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/render/palette.hpp"

namespace zopp::render {

struct ColoredPoint {
    Eigen::Vector3f p_vehicle;
    Rgb color;
};

struct LabeledBox {
    core::Box3 box;  ///< vehicle frame
    Rgb color;
    std::string label;  ///< drawn near the box ("car 12"); may be empty
};

/// One 16-bit mask image (pixel = id, 0 = none) with its size.
struct IdMask {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint16_t> ids;
};

struct CameraOverlay {
    std::vector<ColoredPoint> points;
    std::vector<LabeledBox> boxes;
    const IdMask* mask = nullptr;  ///< outlines drawn where the id changes
    int point_radius_px = 1;
};

/// The image (RGB) with the overlay drawn. The mask, if any, must have the image's size.
[[nodiscard]] core::Image8 draw_camera_view(const core::Image8& image,
                                            const core::CameraSensor& camera,
                                            const CameraOverlay& overlay);

/// The pixel polyline of the 3D segment a-b (vehicle frame), clipped to the part in front of
/// the camera, sampled so that distortion curves it. Empty if the segment is behind.
[[nodiscard]] std::vector<Eigen::Vector2d> project_segment(const core::CameraSensor& camera,
                                                           const Eigen::Vector3d& a_vehicle,
                                                           const Eigen::Vector3d& b_vehicle);

}  // namespace zopp::render
