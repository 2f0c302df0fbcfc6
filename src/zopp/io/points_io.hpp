// SPDX-License-Identifier: MIT
// points/NNNNNN.bin: per LiDAR point (the frame's LiDAR files concatenated in sequence.json
// order) uint16 class id, uint16 reserved, uint32 instance id.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "zopp/core/labels.hpp"

namespace zopp::io {

/// Reads per-point labels. If expected_points is given, the file must hold exactly that many.
/// Throws InputError on a size that is not a whole number of 8-byte records, a count mismatch,
/// or a class id outside the taxonomy.
[[nodiscard]] std::vector<core::PointLabel> read_point_labels(
    const std::filesystem::path& path, std::optional<std::size_t> expected_points = std::nullopt);

void write_point_labels(const std::filesystem::path& path,
                        const std::vector<core::PointLabel>& labels);

}  // namespace zopp::io
