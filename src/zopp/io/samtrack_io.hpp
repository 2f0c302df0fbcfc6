// SPDX-License-Identifier: MIT
// Segment-and-Track-Anything's own output (z-x-yang/Segment-and-Track-Anything,
// seg_track_anything.py save_prediction): one single-channel 8-bit palette PNG per frame, pixel =
// object id (0 = background), named by the 5-digit frame index. SAM-Track stores no class or
// prompt per id, so zopp reads one JSON per camera beside the PNGs that maps ids to prompts.
//
// Layout zopp imports (docs/vision.md):
//   DIR/<CAMERA>/NNNNN.png      palette (or 8-bit grey) PNG, pixel = object id
//   DIR/<CAMERA>/objects.json   {"1": "car", "2": {"prompt": "the red truck", "score": 0.9,
//                                "embedding": [...]}, ...}  (a string is the prompt alone)
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "zopp/core/image.hpp"

namespace zopp::io {

struct SamTrackObject {
    std::uint16_t id = 0;  ///< 1..255
    std::string prompt;
    double score = 1.0;
    std::vector<float> embedding;  ///< may be empty
};

/// DIR/<CAMERA>/NNNNN.png (SAM-Track's {frame_idx:05d}.png).
[[nodiscard]] std::filesystem::path samtrack_frame_path(const std::filesystem::path& dir,
                                                        std::string_view camera,
                                                        std::size_t frame);
/// DIR/<CAMERA>/objects.json.
[[nodiscard]] std::filesystem::path samtrack_objects_path(const std::filesystem::path& dir,
                                                          std::string_view camera);

/// Reads a SAM-Track mask: palette indices (not colours) or grey values as ids. Throws
/// InputError naming the file if it is missing, not an 8-bit one-channel or palette PNG.
[[nodiscard]] core::Image16 read_samtrack_mask(const std::filesystem::path& path);
/// Writes ids (<= 255) as a palette PNG as SAM-Track does (for fixtures and exports).
void write_samtrack_mask(const std::filesystem::path& path, const core::Image16& ids);

/// Reads objects.json, sorted by id. Ids must be 1..255 and unique.
[[nodiscard]] std::vector<SamTrackObject> read_samtrack_objects(const std::filesystem::path& path);

}  // namespace zopp::io
