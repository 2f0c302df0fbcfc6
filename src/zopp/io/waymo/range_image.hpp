// SPDX-License-Identifier: MIT
// Waymo range images to points. A range image is an [H, W, C] float tensor (channel 0 range in
// metres, channel 1 intensity); row r has beam inclination incl[H - 1 - r] (the calibration lists
// inclinations ascending, row 0 is the highest beam), and column c has azimuth
//   az(c) = ((W - c - 0.5) / W * 2 - 1) * pi - atan2(E[1][0], E[0][0])
// in the laser frame (E = laser->vehicle extrinsic; columns are laid out in the vehicle's azimuth).
// A cell with range > 0 is a return: p_laser = r * (cos az cos incl, sin az cos incl, sin incl).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"

namespace zopp::io::waymo {

/// A decoded [height, width, channels] float tensor, row-major. values points into storage
/// owned by owner (the parsed message), so decoding copies the floats only once.
struct RangeTensor {
    int height = 0;
    int width = 0;
    int channels = 0;
    const float* values = nullptr;
    std::shared_ptr<const void> owner;

    [[nodiscard]] float at(int row, int col, int channel) const {
        return values[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                       static_cast<std::size_t>(col)) *
                          static_cast<std::size_t>(channels) +
                      static_cast<std::size_t>(channel)];
    }
};

/// Row inclinations (radians) of a laser: per-beam if given (ascending, as calibrated), else
/// uniform over [min, max] at the centres of height bins; returned in range-image row order.
[[nodiscard]] std::vector<double> row_inclinations_rad(const std::vector<double>& beam_inclinations,
                                                       double inclination_min_rad,
                                                       double inclination_max_rad,
                                                       int height);

/// Appends the returns of a range image to cloud, in the frame vehicle frame. pixel_pose, when
/// given ([H, W, 6]: roll, pitch, yaw, x, y, z of vehicle->world per cell, TOP laser only),
/// corrects for the motion during the sweep: p = T_world_frame^-1 * T_world_pixel * E * p_laser.
void append_range_image_points(const RangeTensor& range_image,
                               const std::vector<double>& row_inclinations_rad,
                               const core::SE3& T_vehicle_laser,
                               const RangeTensor* pixel_pose,
                               const core::SE3& T_world_vehicle,
                               core::PointCloud& cloud);

}  // namespace zopp::io::waymo
