// SPDX-License-Identifier: MIT
// PCD point files (the Point Cloud Library's format, v0.7): x, y, z and an intensity-like field
// (see is_intensity_name; 0 when absent), in any order among other fields, which are skipped.
// FIELDS, SIZE, TYPE and COUNT are honoured; DATA ascii, binary and binary_compressed (LZF,
// decompressed here). VIEWPOINT is the sensor's pose for the points, which are taken as they are.
#pragma once

#include <filesystem>

#include "zopp/io/pointcloud/lzf.hpp"
#include "zopp/io/pointcloud/point_file.hpp"

namespace zopp::io::pointcloud {

/// Reads a PCD file. Throws InputError (naming the file and the header line or point at fault)
/// for a bad header, no x, y, z fields, or data that ends early.
[[nodiscard]] PointFile read_pcd(const std::filesystem::path& path);

}  // namespace zopp::io::pointcloud
