// SPDX-License-Identifier: MIT
// The KITTI 3D object layout (calib/, velodyne/, image_2/, label_2/ with one file per frame id)
// to zopp-sequence/1 folders: every frame has its own calibration, so each frame becomes its own
// one-frame sequence, DIR/<frame id>/ (DESIGN.md section 4).
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "zopp/core/taxonomy.hpp"
#include "zopp/io/convert/progress.hpp"

namespace zopp::io::kitti {

/// KITTI's Velodyne is mounted 1.73 m above the ground (the published setup): zopp's vehicle
/// frame is the Velodyne frame moved down onto the ground.
inline constexpr double kVelodyneHeightM = 1.73;

/// Converts the folder input (holding calib/ and velodyne/, optionally image_2/ and label_2/)
/// into out/<frame id>/ for every velodyne/<frame id>.bin.
void convert_kitti(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress = {});

/// The zopp class of a KITTI object type; empty for Misc, DontCare and unknown types.
[[nodiscard]] std::optional<core::ClassId> class_of_type(std::string_view type);

}  // namespace zopp::io::kitti
