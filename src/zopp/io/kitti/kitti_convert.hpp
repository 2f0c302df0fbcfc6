// SPDX-License-Identifier: MIT
// KITTI to zopp-sequence/1 folders, in its two layouts:
// - 3D object (calib/, velodyne/, image_2/, label_2/ with one file per frame id): every frame has
//   its own calibration, so each frame becomes its own one-frame sequence, DIR/<frame id>/
//   (docs/formats.md);
// - tracking (calib/<seq>.txt, velodyne/<seq>/, image_02/<seq>/, label_02/<seq>.txt,
//   oxts/<seq>.txt): one calibration per sequence, so each becomes a sequence DIR/<seq>/.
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

/// Converts the folder input into out: the tracking layout if is_tracking_layout(input), else the
/// object layout (calib/ and velodyne/, optionally image_2/ and label_2/) into out/<frame id>/
/// for every velodyne/<frame id>.bin.
void convert_kitti(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress = {});

/// True if input holds the tracking layout: velodyne/ or image_02/ with per-sequence subfolders,
/// or oxts/ or label_02/ (the object layout has files directly in velodyne/ and image_2/).
[[nodiscard]] bool is_tracking_layout(const std::filesystem::path& input);

/// Converts a tracking-layout folder into out/<seq>/ for every velodyne/<seq>/ (calib/<seq>.txt
/// and oxts/<seq>.txt required; image_02/<seq>/ and label_02/<seq>.txt when present).
void convert_kitti_tracking(const std::filesystem::path& input,
                            const std::filesystem::path& out,
                            const ConvertProgress& progress = {});

/// The zopp class of a KITTI object type (Car, Van, Truck, Tram, Pedestrian, Person_sitting,
/// Cyclist), or of a zopp thing class name with a capital first letter (Bus, Sign, Barrier, ...,
/// as zopp export writes the classes KITTI lacks); empty for Misc, DontCare and unknown types.
[[nodiscard]] std::optional<core::ClassId> class_of_type(std::string_view type);

}  // namespace zopp::io::kitti
