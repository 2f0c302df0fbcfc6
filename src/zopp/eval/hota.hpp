// SPDX-License-Identifier: MIT
// HOTA (Luiten et al. 2021, as TrackEval computes it) over a sequence's 3D boxes: the mean over
// alpha = 0.05 ... 0.95 of sqrt(DetA x AssA), matches by Hungarian on alignment x IoU.
#pragma once

#include <vector>

#include "zopp/eval/tracking.hpp"

namespace zopp::eval::detail {

struct HotaResult {
    double hota = 0.0, deta = 0.0, assa = 0.0;
};

/// HOTA of the predictions scoring at least cutoff, those marked ignorable (on don't-care ground
/// truth) dropped as TrackEval's preprocessing drops them.
[[nodiscard]] HotaResult hota(const std::vector<FrameBoxes>& frames,
                              const std::vector<std::vector<char>>& ignorable,
                              double cutoff);

}  // namespace zopp::eval::detail
