// SPDX-License-Identifier: MIT
// masks/ of a run folder or of gt/ (docs/formats.md): per camera and frame a uint16 instance
// PNG (pixel = the camera's track id, 0 = none) and a uint8 semantic PNG (pixel = class id), and
// masks/tracks.json (zopp-mask-tracks/1): per camera per id, class, prompt, score, global id and
// optionally an appearance embedding.
#pragma once

#include <filesystem>
#include <string_view>

#include "zopp/core/image.hpp"
#include "zopp/core/mask_tracks.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/image_io.hpp"

namespace zopp::io {

inline constexpr std::string_view kMaskTracksFormat = "zopp-mask-tracks/1";

/// Reads a tracks.json. Every camera of the file must be one of info's (a camera the sequence
/// does not have is an error); a camera of info that the file lacks has no tracks. Ids must be
/// in 1..65535 and unique per camera; classes taxonomy names. Lists come back sorted by id.
[[nodiscard]] core::MaskTrackTable read_mask_tracks(const std::filesystem::path& path,
                                                    const core::SequenceInfo& info);

/// Writes a tracks.json atomically (cameras in info order; embeddings only where not empty).
void write_mask_tracks(const std::filesystem::path& path,
                       const core::SequenceInfo& info,
                       const core::MaskTrackTable& table);

/// The masks of one camera in one frame.
struct CameraMasks {
    Image16 instance;       ///< pixel = track id of this camera (0 = none)
    core::Image8 semantic;  ///< one channel, pixel = class id; empty if the file does not exist
};

/// masks_dir/<CAMERA>/NNNNNN.png (and _semantic.png where present), checked against the camera's
/// calibrated size, and every non-zero id against table (an id missing from tracks.json is an
/// error naming the PNG). Throws InputError naming the file.
[[nodiscard]] CameraMasks read_camera_masks(const std::filesystem::path& masks_dir,
                                            const core::SequenceInfo& info,
                                            std::size_t camera,
                                            std::size_t frame,
                                            const core::MaskTrackTable* table);

/// The instance and semantic PNG paths of a camera and frame.
[[nodiscard]] std::filesystem::path instance_mask_path(const std::filesystem::path& masks_dir,
                                                       std::string_view camera,
                                                       std::size_t frame);
[[nodiscard]] std::filesystem::path semantic_mask_path(const std::filesystem::path& masks_dir,
                                                       std::string_view camera,
                                                       std::size_t frame);

}  // namespace zopp::io
