// SPDX-License-Identifier: MIT
// nuScenes samples to zopp-sequence/1 folders. Two layouts are read:
//  - an mmdetection3d info folder (derived/info.json, the info-v1.1 pickle as JSON, beside the
//    camera JPEGs and LIDAR_TOP .pcd.bin files): cameras, LiDAR, calibration, boxes;
//  - a SurroundOcc-style keyframe folder (derived/frames.json with pc/, pc_seman/): LiDAR,
//    lidarseg labels, boxes with instance tokens, lidar->ego calibration and ego poses.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "zopp/core/taxonomy.hpp"
#include "zopp/io/convert/progress.hpp"

namespace zopp::io::nuscenes {

/// Converts the folder input (either layout, detected by its derived/ file) into out.
void convert_nuscenes(const std::filesystem::path& input,
                      const std::filesystem::path& out,
                      const ConvertProgress& progress = {});

/// zopp class of a nuScenes detection class name (mmdet3d's 10 classes, barrier included);
/// empty for any other name.
[[nodiscard]] std::optional<core::ClassId> class_of_detection_name(std::string_view name);

/// zopp class of a nuScenes-lidarseg 16-class challenge id (0 noise ... 16 vegetation).
[[nodiscard]] core::ClassId class_of_lidarseg16(unsigned id);

}  // namespace zopp::io::nuscenes
