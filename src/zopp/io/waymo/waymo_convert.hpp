// SPDX-License-Identifier: MIT
// Waymo Open Dataset v1 segment (.tfrecord of Frame records) to a zopp-sequence/1 folder.
#pragma once

#include <filesystem>
#include <optional>

#include "zopp/core/taxonomy.hpp"
#include "zopp/io/convert/progress.hpp"

namespace zopp::io::waymo {

/// Converts one segment file (or a folder holding exactly one) into the (empty, existing) folder
/// out: sequence.json, poses.json, frames/NNNNNN/lidar_<LASER>.bin (first and second returns,
/// vehicle frame), <CAMERA>.jpg (bytes unchanged), gt/boxes.json from laser_labels, gt/masks/ from
/// camera panoptic labels. Throws InputError naming the file (and record) on bad input.
void convert_waymo(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress = {});

/// The zopp class of a Waymo laser label type (1 vehicle, 2 pedestrian, 3 sign, 4 cyclist);
/// empty for TYPE_UNKNOWN and unknown values.
[[nodiscard]] std::optional<core::ClassId> class_of_label_type(int type);

/// The zopp class of a Waymo camera segmentation class (0..28); unlabeled where zopp has none.
[[nodiscard]] core::ClassId class_of_camera_segmentation(int type);

}  // namespace zopp::io::waymo
