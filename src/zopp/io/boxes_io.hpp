// SPDX-License-Identifier: MIT
// boxes.json (docs/formats.md): {"format": "zopp-boxes/1", "tracks": [{id, class, motion,
// boxes: [{frame, center, size, heading, score, num_points[, difficulty]}]}]}; boxes in the
// vehicle frame of their frame.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "zopp/core/labels.hpp"

namespace zopp::io {

inline constexpr std::string_view kBoxesFormat = "zopp-boxes/1";

/// Reads and validates tracks: ids positive and unique, thing classes, motion "static" or
/// "dynamic", frames strictly increasing within a track (and below frame_count when given),
/// positive sizes, scores in [0, 1], difficulty 1 or 2 when present.
[[nodiscard]] std::vector<core::Track> read_boxes(
    const std::filesystem::path& path, std::optional<std::size_t> frame_count = std::nullopt);

/// Writes tracks atomically; difficulty is written only where it is set (ground truth).
void write_boxes(const std::filesystem::path& path, const std::vector<core::Track>& tracks);

[[nodiscard]] std::string_view motion_name(core::MotionState motion);

}  // namespace zopp::io
