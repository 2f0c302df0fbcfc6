// SPDX-License-Identifier: MIT
// Which side of a fitted rectangle is an elongated object's length, from the viewpoint and the
// class's size distribution (docs/boxes.md, "Long axis"). A face the sensor sees squarely shows
// its whole extent (the face is its own silhouette) unless something hides part of it; the
// extent that runs away from the sensor is hidden behind that face. So a 1.8 m face seen from
// behind is a width: a car's length is never 1.8 m. Each hypothesis ("axis 1 is the length",
// "axis 2 is the length") is scored by how far the extents fall from the sizes it expects, in
// class standard deviations: an extent above the size always counts (no view shows more than
// the object), an extent below it counts in proportion to how squarely its face was seen, and at
// most three standard deviations' worth (kMaxShortfallCost: a face can be partly hidden; where
// every face is short past that, the squarer one is taken for the width). Where
// the road's direction is known (static vehicles park along the street) it adds a small term
// that only decides between hypotheses the extents cannot tell apart. Pure.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "zopp/boxes/lshape.hpp"

namespace zopp::boxes {

/// A class's size distribution: means and standard deviations (m) of length and width.
struct FootprintPrior {
    double length_m = 0.0, width_m = 0.0;
    double length_sd_m = 0.0, width_sd_m = 0.0;
};

struct AxisChoice {
    double yaw_rad = 0.0;           ///< the chosen length axis (mod pi)
    double cost_axis1 = 0.0;        ///< the "axis 1 is the length" hypothesis' cost
    double cost_axis2 = 0.0;        ///< the "axis 2 is the length" hypothesis' cost
    bool longer_is_length = true;   ///< the choice agrees with "the longer side is the length"
    bool hidden_tie_break = false;  ///< every face short past the cap: the tie-break applied
};

/// The road's term, at a right angle to the road: worth half a standard deviation squared, so
/// that it never outweighs an extent that is a standard deviation off.
inline constexpr double kRoadAxisCost = 0.5;

/// The most a face's shortfall (its extent below the size a hypothesis expects) costs: 9, three
/// standard deviations squared. A face seen squarely shows its whole extent only when nothing
/// hides it and every part of it returns: a parked car behind another, or a far car's dark
/// paint and glass (no return at 100 m and more), shows a fraction of its side. An object three
/// spreads smaller than its class is rarer (0.13% of a normal class) than a partly seen face, so
/// past that point a short face is no evidence against the hypothesis. An extent above the size
/// is not capped: no view shows more than the object.
inline constexpr double kMaxShortfallCost = 9.0;

/// The partial-view tie-break, where every face is short past the cap under both hypotheses (a
/// corner patch, or a short stretch of one face): the extents cannot reject either and the flat
/// cap costs them alike, so the road's term alone would decide, wrongly for a car parked across
/// the street. An occluder's edge (or the end of a dark stretch of paint) falls anywhere along a
/// face with equal chance, so the visible part of a face of size S is uniform in [0, S] and the
/// observed extent has likelihood 1 / S: each capped face also costs squareness x 2 ln(S), i.e.
/// the hypotheses differ by 2 (square_length_face - square_width_face) ln(length / width), 1.8
/// for a car seen squarely on one face (over the road's 0.5). A 0.6 m patch of a face seen
/// squarely is then a width (its 1.8 m face is likelier to show 0.6 m than a 4.5 m one is).
/// Only in this regime: where one hypothesis is within the cap its extents carry evidence and
/// the flat cap stands (session 7: a log tail on every capped face, a weaker form of the same
/// idea, lost a diagonal view's box for each corner patch it won).

/// viewpoints: sensor positions (same frame as rect) that saw the points.
[[nodiscard]] AxisChoice choose_length_axis(const Rect2& rect,
                                            std::span<const Eigen::Vector2d> viewpoints,
                                            const FootprintPrior& prior,
                                            std::optional<double> road_axis_rad);

}  // namespace zopp::boxes
