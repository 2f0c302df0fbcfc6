// SPDX-License-Identifier: MIT
// Across time (paper 3.1.2): groups that end linked to groups that start shortly after.
#pragma once

#include <span>

#include "zopp/associate/groups.hpp"

namespace zopp::associate::detail {

/// One assignment over all group ends and starts (link_similarity: class, appearance, location
/// or, with Method::k3d, the constant-velocity 3D position); counts temporal_links in result.
void join_across_time(const AssociationConfig& config,
                      std::span<const TrackObservations> tracks,
                      Groups& groups,
                      AssociationResult& result);

}  // namespace zopp::associate::detail
