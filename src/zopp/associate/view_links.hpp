// SPDX-License-Identifier: MIT
// Across cameras (paper 3.1.2): tracks of different cameras that see one object in the same
// frames, joined strongest pair first.
#pragma once

#include <span>

#include "zopp/associate/groups.hpp"

namespace zopp::associate::detail {

/// Joins, in groups, the pairs of tracks of two cameras matched in enough of their common frames
/// (AssociationConfig::min_vote_fraction), strongest first, never two tracks of one camera at
/// the same time; counts view_links and rejected_links in result.
void join_views(const AssociationConfig& config,
                std::span<const TrackObservations> tracks,
                Groups& groups,
                AssociationResult& result);

}  // namespace zopp::associate::detail
