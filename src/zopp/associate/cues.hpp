// SPDX-License-Identifier: MIT
// The similarity cues of two observations or groups (paper 3.1.2: appearance, panoramic
// location, and the 3D-aware overlap) and how they combine.
#pragma once

#include "zopp/associate/association.hpp"

namespace zopp::associate::detail {

struct Cues {
    double appearance = 0.5;
    double location = 0.0;
    double overlap = -1.0;  // < 0: no 3D cue
};

/// The weighted mean of the cues present (the overlap only with Method::k3d and a 3D cue).
[[nodiscard]] double combine(const AssociationConfig& config, const Cues& cues);

// The 3D cue of two observations (of the same frame if same_frame, so point indices compare).
[[nodiscard]] double overlap_cue(const AssociationConfig& config,
                                 const Observation& a,
                                 const Observation& b,
                                 bool same_frame,
                                 double distance_scale_m);

}  // namespace zopp::associate::detail
