// SPDX-License-Identifier: MIT
// A camera's panoptic label (16-bit PNG, class * divisor + local instance) as zopp's ground-truth
// masks, and the instances seen as gt/masks/tracks.json.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "zopp/core/mask_tracks.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/waymo/waymo_record.hpp"

namespace zopp::io::waymo::detail {

/// Global instance id -> class, per camera name.
using MaskTrackClasses = std::map<std::string, std::map<std::uint32_t, core::ClassId>>;

// Writes gt/masks/<CAMERA>/NNNNNN.png (uint16 instance = global id) and _semantic.png.
void write_panoptic(const RecordContext& where,
                    const std::filesystem::path& out,
                    const std::string& camera,
                    const core::CameraSensor& sensor,
                    std::size_t frame_index,
                    const wire::PanopticLabel& label,
                    MaskTrackClasses& mask_tracks);

// The panoptic labels' instances as gt/masks/tracks.json: every id is its own global id.
core::MaskTrackTable mask_track_table(const core::SequenceInfo& info,
                                      const MaskTrackClasses& tracks);

}  // namespace zopp::io::waymo::detail
