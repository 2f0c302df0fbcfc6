// SPDX-License-Identifier: MIT
// Argoverse 2 sensor-dataset log (its derived CSV / binary tables) to a zopp-sequence/1 folder.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "zopp/core/taxonomy.hpp"
#include "zopp/io/convert/progress.hpp"

namespace zopp::io::av2 {

/// Converts a log folder holding derived/sensors/lidar/<timestamp_ns>.bin sweeps,
/// derived/annotations.csv, derived/city_SE3_egovehicle.csv and
/// derived/calibration/egovehicle_SE3_sensor.csv into out: one frame per sweep, the two LiDARs
/// (up_lidar = laser_number 0..31, down_lidar = 32..63), cuboids at the sweep timestamps as
/// gt/boxes.json, and per-point labels from the cuboids as gt/points/.
void convert_av2(const std::filesystem::path& input,
                 const std::filesystem::path& out,
                 const ConvertProgress& progress = {});

/// The zopp class of an AV2 annotation category name; empty where zopp has no thing class.
[[nodiscard]] std::optional<core::ClassId> class_of_category(std::string_view category);

}  // namespace zopp::io::av2
