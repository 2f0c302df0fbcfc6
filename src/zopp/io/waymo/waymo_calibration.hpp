// SPDX-License-Identifier: MIT
// The segment's calibration (context of the first frame): cameras in zopp's OpenCV frame and the
// lasers' extrinsics and beam inclinations.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "zopp/core/sequence.hpp"
#include "zopp/io/waymo/waymo_record.hpp"

namespace zopp::io::waymo::detail {

struct LaserCalibration {
    std::string name;
    core::SE3 T_vehicle_laser;
    std::vector<double> beam_inclinations;
    double inclination_min = 0.0;
    double inclination_max = 0.0;
};

struct Calibration {
    std::string name;
    std::vector<int> camera_ids;
    std::vector<core::CameraSensor> cameras;
    std::map<int, LaserCalibration> lasers;
};

/// Every camera and laser calibration of context, checked (each sensor once, 9 intrinsics, rigid
/// extrinsics); cameras in camera-id order.
[[nodiscard]] Calibration read_calibration(const RecordContext& where,
                                           const wire::Context& context);

}  // namespace zopp::io::waymo::detail
