// SPDX-License-Identifier: MIT
// What both nuScenes layouts read alike: matrices and poses, LiDAR records to the vehicle
// frame, and the files a sample names.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/io/convert/progress.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/npy.hpp"

namespace zopp::io::nuscenes::detail {

inline constexpr double kDynamicSpeedMps = 0.5;  // same threshold as the Waymo reader
inline constexpr double kKeyframeRateHz = 2.0;   // nuScenes annotates keyframes at 2 Hz
inline constexpr const char* kLidarName = "LIDAR_TOP";

/// A 3x3 or 4x4 nested list (a 3x3 in the top-left of an identity 4x4).
[[nodiscard]] Eigen::Matrix4d read_matrix(const JsonField& field, int rows);
/// A 4x4 nested list that must be a rigid transform.
[[nodiscard]] core::SE3 read_rigid(const JsonField& field);
/// nuScenes translation + quaternion (w, x, y, z) records (calibrated_sensor, ego_pose).
[[nodiscard]] core::SE3 read_quaternion_pose(const JsonField& field);

/// x, y, z, intensity from float32 records of `stride` values (the .pcd.bin has 5: x, y, z,
/// intensity, ring), mapped from the LiDAR frame to the vehicle frame.
[[nodiscard]] core::PointCloud lidar_to_vehicle(const std::filesystem::path& file,
                                                const std::vector<float>& values,
                                                std::size_t stride,
                                                const core::SE3& T_vehicle_lidar);

/// A file the sample names (img_path, lidar_path, files.pc): relative, inside the sample folder.
[[nodiscard]] std::filesystem::path sample_file(const std::filesystem::path& input,
                                                const JsonField& field);

/// A .npy file; InputError naming it when it is not one.
[[nodiscard]] NpyArray read_npy(const std::filesystem::path& file);

/// The mmdetection3d info layout (derived/info.json, scene-0061 keyframe).
void convert_mmdet3d(const std::filesystem::path& input,
                     const std::filesystem::path& out,
                     const ConvertProgress& progress);
/// The SurroundOcc keyframe layout (derived/frames.json, seq11).
void convert_keyframes(const std::filesystem::path& input,
                       const std::filesystem::path& out,
                       const ConvertProgress& progress);

}  // namespace zopp::io::nuscenes::detail
