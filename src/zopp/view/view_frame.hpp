// SPDX-License-Identifier: MIT
// The per-frame preparation of `zopp view`: point downsampling and packing, box outlines in the
// camera images, masks blended into the images. Pure: data in, data out.
#pragma once

#include <span>
#include <vector>

#include "zopp/core/image.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/view/view_scene.hpp"

namespace zopp::view {

/// cap indices spread evenly over [0, n) (floor(i * n / cap)), or all of them when n <= cap:
/// deterministic, and every part of the sweep keeps the same share of its points.
[[nodiscard]] std::vector<std::size_t> downsample_indices(std::size_t n, std::size_t cap);

/// Packs the kept points, laid out for typed arrays: int16 x, y, z in centimetres of the vehicle
/// frame [3n], uint16 instance id (low 16 bits, for colour) [n], uint8 intensity (times
/// intensity_scale, clamped to [0, 1], times 255) [n], uint8 class id [n]. Points beyond
/// +-327 m on an axis are dropped. labels may be empty (no per-point labels: zeros).
[[nodiscard]] PackedPoints pack_points(std::span<const core::PointXYZI> points,
                                       std::span<const core::PointLabel> labels,
                                       std::size_t cap,
                                       double intensity_scale);

/// The intensity_scale that maps the 99th percentile of a sweep's intensities to 1 (1 when the
/// sweep has no positive intensity): LiDARs report 0-1, 0-255 or raw return strength.
[[nodiscard]] double intensity_scale_of(std::span<const core::PointXYZI> points);

/// The box's 12 edges and its heading mark projected into the camera, clipped at the camera's
/// near plane, as pixel segments x0,y0,x1,y1,... between the projected ends of each edge (the
/// lens's bending of long edges is not kept: 4 numbers an edge keep a 200-frame file small),
/// scaled by scale (embedded image / calibrated image) and rounded to whole pixels. Empty when
/// no sample of the projected edges falls inside the image.
[[nodiscard]] std::vector<std::int16_t> box_segments(const core::CameraSensor& camera,
                                                     const core::Box3& box_vehicle,
                                                     double scale);

/// The image with each masked pixel (id > 0) blended towards its instance colour with alpha.
/// The mask must have the image's size; ids are colours only (render::instance_color).
[[nodiscard]] core::Image8 blend_mask(const core::Image8& image,
                                      const core::Image16& mask,
                                      double alpha);

/// The image scaled down (area averaging) to width_px, keeping its aspect ratio; unchanged when
/// it is not wider.
[[nodiscard]] core::Image8 fit_width(const core::Image8& image, int width_px);

}  // namespace zopp::view
