// SPDX-License-Identifier: MIT
// LiDAR files of a sequence: float32 x, y, z, intensity per point, little-endian, vehicle frame.
#pragma once

#include <filesystem>

#include "zopp/core/point_cloud.hpp"

namespace zopp::io {

/// Reads a LiDAR file. Throws InputError if its size is not a whole number of 16-byte records,
/// if it holds no points, or if a point is not finite (unless allow_non_finite: a stage that
/// skips and counts such points, as lift does, reads them as they are).
[[nodiscard]] core::PointCloud read_lidar_file(const std::filesystem::path& path,
                                               bool allow_non_finite = false);

/// The number of points of a LiDAR file from its size alone (no read): throws InputError, with
/// read_lidar_file's messages, if it is missing, empty or not a whole number of 16-byte records.
[[nodiscard]] std::size_t lidar_file_points(const std::filesystem::path& path);

/// Writes a LiDAR file atomically.
void write_lidar_file(const std::filesystem::path& path, const core::PointCloud& cloud);

}  // namespace zopp::io
