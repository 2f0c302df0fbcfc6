// SPDX-License-Identifier: MIT
// An object's height from sparse beams and a class height distribution. The returns say the top
// is at least the highest return; the next beam above (beams.hpp) says it is below the height
// that beam passes at. The class's height distribution, truncated to that interval, gives the
// expected height: a roof between beams 0.7 m apart gets the class's typical height when that
// lies in the gap, the highest return when the class is lower, the ceiling when it is higher; a
// few-point object (an interval from almost nothing to the ceiling) gets the class's height.
// Pure.
#pragma once

#include <limits>
#include <span>

namespace zopp::boxes {

/// Where an object's height lies from one view (m above its bottom): [at_least, at_most], and
/// a softer bound: heights above silent_at_most_m are silent_weight times as likely as below
/// it (a beam passed there without a return; had the object reached it, it would have sent
/// nothing back with that probability: beams.hpp).
struct HeightInterval {
    double at_least_m = 0.0;
    double at_most_m = std::numeric_limits<double>::infinity();
    double silent_at_most_m = std::numeric_limits<double>::infinity();
    double silent_weight = 1.0;
};

/// A step of a height likelihood: heights above at_m are `factor` times as likely.
struct HeightStep {
    double at_m = 0.0;
    double factor = 1.0;
};

/// A normal height distribution of a class (mean and standard deviation, m); sd <= 0: unknown.
struct HeightPrior {
    double mean_m = 0.0;
    double sd_m = 0.0;
};

/// The mean of the prior truncated to [lo, hi] (hi may be +infinity); lo when hi < lo (the
/// returns are the stronger evidence), lo when the prior is unknown and hi is infinite, the
/// interval's middle when the prior is unknown and hi is finite.
[[nodiscard]] double expected_height(double lo_m, double hi_m, const HeightPrior& prior);

/// The mean of the prior truncated to [lo, hi] and multiplied by the steps' likelihood (the
/// product of the factors of the steps below a height); expected_height without steps, and
/// where the prior is unknown.
[[nodiscard]] double expected_height(double lo_m,
                                     double hi_m,
                                     std::span<const HeightStep> steps,
                                     const HeightPrior& prior);

/// One interval from several views: the views each bound the same object, so the interval is
/// their intersection, taken robustly (a quantile of the lower bounds from above and of the
/// upper bounds from below) against a stray high return. q: e.g. 0.8.
[[nodiscard]] HeightInterval combine_intervals(std::span<const HeightInterval> views, double q);

}  // namespace zopp::boxes
