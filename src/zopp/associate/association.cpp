// SPDX-License-Identifier: MIT
#include "zopp/associate/association.hpp"

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "zopp/associate/groups.hpp"
#include "zopp/associate/time_links.hpp"
#include "zopp/associate/view_links.hpp"

namespace zopp::associate {
namespace {

using detail::Groups;

// Step 4: global ids by first appearance (frame, camera, id).
void assign_global_ids(std::span<const TrackObservations> tracks,
                       Groups& groups,
                       AssociationResult& result) {
    using First = std::tuple<std::uint32_t, std::size_t, std::uint16_t, std::size_t>;
    std::vector<First> firsts;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        if (groups.find(i) != i) continue;
        First best{UINT32_MAX, 0, 0, i};
        for (const std::size_t m : groups.members[i]) {
            const TrackObservations& t = tracks[m];
            const std::uint32_t f = t.frames.empty() ? UINT32_MAX : t.frames.front().frame;
            best = std::min(best, std::make_tuple(f, t.camera, t.id, i));
        }
        firsts.push_back(best);
    }
    std::sort(firsts.begin(), firsts.end());
    for (std::size_t k = 0; k < firsts.size(); ++k) {
        for (const std::size_t m : groups.members[std::get<3>(firsts[k])])
            result.global_ids[m] = static_cast<std::uint32_t>(k + 1);
    }
    result.num_objects = firsts.size();
}

}  // namespace

AssociationResult associate_tracks(const AssociationConfig& config,
                                   std::span<const TrackObservations> tracks) {
    AssociationResult result;
    result.global_ids.assign(tracks.size(), 0);
    if (tracks.empty()) return result;
    Groups groups(tracks.size());
    detail::join_views(config, tracks, groups, result);
    detail::join_across_time(config, tracks, groups, result);
    assign_global_ids(tracks, groups, result);
    return result;
}

}  // namespace zopp::associate
