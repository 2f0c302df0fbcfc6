// SPDX-License-Identifier: MIT
// The segment's laser labels as zopp tracks (gt/boxes.json).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/io/waymo/waymo_record.hpp"

namespace zopp::io::waymo::detail {

struct TrackBuilder {
    std::map<std::string, std::size_t> index_of_id;  // Waymo string id -> tracks index
    std::vector<core::Track> tracks;
    std::vector<double> max_speed_mps;
};

/// Adds the boxes of frame's laser labels to their tracks (new ids open tracks).
void add_laser_labels(const RecordContext& where,
                      const wire::Frame& frame,
                      std::size_t frame_index,
                      TrackBuilder& builder);

/// Marks each track dynamic when its labelled speed ever exceeds kDynamicSpeedMps.
void set_motion_states(TrackBuilder& builder);

}  // namespace zopp::io::waymo::detail
