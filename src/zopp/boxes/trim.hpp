// SPDX-License-Identifier: MIT
// The trimmed extent of an object's aggregate along one axis, against stray returns (mask
// bleeding, a wrong association) without eating a sparse face. A plain quantile trim assumes
// the returns are spread evenly over the object; a LiDAR's are not: the density falls with the
// square of the range and with the incidence angle, so a car seen from 6 m has ten times more
// returns on its near end than on its far end (measured on the Argoverse 2 sample: 756 against
// 19 per 0.38 m of length), and a 1% trim cut 0.4 m off that far end. So the quantile only
// starts the bound: it moves back outwards over every point that continues the body without a
// gap wider than `gap_m` (a face's returns projected on an axis lie a scan step apart, range x
// azimuth step: 0.03 m at 8 m, 0.3 m at 80 m for a 0.2-degree step); what lies beyond such a gap
// is not the surface. Pure.
#pragma once

#include <span>
#include <vector>

namespace zopp::boxes {

struct TrimmedInterval {
    double lo = 0.0;
    double hi = 0.0;
};

/// [lo, hi] of `values` (reordered: sorted) between the `fraction` and 1 - `fraction`
/// quantiles, each widened outwards over the values within `gap_m` of the next inward one
/// (gap_m <= 0: the plain quantiles), then by `margin_m`. Empty values: {0, 0}.
[[nodiscard]] TrimmedInterval trimmed_interval(std::vector<double>& values,
                                               double fraction,
                                               double gap_m,
                                               double margin_m);

/// An interval of `sorted` (ascending; from trimmed_interval with the same margin_m) longer than
/// the object can be (max_extent_m: 1.5 times its class's mean size, static_track.cpp's
/// kMaxSizeRatio) holds a neighbour that
/// the mask bled onto (a car parked 1 m behind, a bicyclist beside it; both on the synthetic
/// drive's lift labels, each more than the trimmed fraction of the points): it is cut at its
/// widest gap between neighbours, keeping the side that holds the median, until it fits or no
/// gap is wider than gap_m (one continuous surface is never cut).
[[nodiscard]] TrimmedInterval split_oversized(std::span<const double> sorted,
                                              TrimmedInterval interval,
                                              double max_extent_m,
                                              double gap_m,
                                              double margin_m);

}  // namespace zopp::boxes
