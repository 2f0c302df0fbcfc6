// SPDX-License-Identifier: MIT
#include "zopp/boxes/reexpress.hpp"

#include <stdexcept>
#include <vector>

namespace zopp::boxes {

void reexpress_boxes(std::span<core::Track> tracks,
                     std::span<const core::SE3> T_world_vehicle_used,
                     std::span<const core::SE3> T_world_vehicle_out) {
    if (T_world_vehicle_used.size() != T_world_vehicle_out.size())
        throw std::invalid_argument("reexpress_boxes: pose spans differ in length");
    std::vector<core::SE3> T_out_used(T_world_vehicle_used.size());
    for (std::size_t f = 0; f < T_out_used.size(); ++f)
        T_out_used[f] = T_world_vehicle_out[f].inverse() * T_world_vehicle_used[f];
    for (core::Track& track : tracks)
        for (core::TrackBox& tb : track.boxes) {
            if (tb.frame >= T_out_used.size())
                throw std::invalid_argument("reexpress_boxes: a box's frame is out of range");
            tb.box = core::transform_box(T_out_used[tb.frame], tb.box);
        }
}

}  // namespace zopp::boxes
