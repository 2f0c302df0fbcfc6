// SPDX-License-Identifier: MIT
#include "zopp/associate/groups.hpp"

namespace zopp::associate::detail {

// Two tracks of one camera seen in a common frame cannot be one object.
bool tracks_conflict(const TrackObservations& a, const TrackObservations& b) {
    if (a.camera != b.camera) return false;
    auto i = a.frames.begin();
    auto j = b.frames.begin();
    while (i != a.frames.end() && j != b.frames.end()) {
        if (i->frame < j->frame) {
            ++i;
        } else if (j->frame < i->frame) {
            ++j;
        } else {
            return true;
        }
    }
    return false;
}

bool groups_conflict(Groups& groups,
                     std::span<const TrackObservations> tracks,
                     std::size_t ra,
                     std::size_t rb) {
    for (const std::size_t x : groups.members[ra])
        for (const std::size_t y : groups.members[rb])
            if (tracks_conflict(tracks[x], tracks[y])) return true;
    return false;
}

}  // namespace zopp::associate::detail
