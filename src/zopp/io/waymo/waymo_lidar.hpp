// SPDX-License-Identifier: MIT
// A laser's range images (first and second return) as world-frame points.
#pragma once

#include "zopp/core/point_cloud.hpp"
#include "zopp/io/waymo/waymo_calibration.hpp"

namespace zopp::io::waymo::detail {

/// The returns of both range images of laser, with the per-pixel pose where the record has one.
[[nodiscard]] core::PointCloud laser_points(const RecordContext& where,
                                            const wire::Laser& laser,
                                            const LaserCalibration& calibration,
                                            const core::SE3& T_world_vehicle);

}  // namespace zopp::io::waymo::detail
