// SPDX-License-Identifier: MIT
// The largest size an object of a class can have (docs/lift.md "Depth-size consistency"): the
// upper bounds the lift's size filter tests a cluster's depth against. They are physical limits
// (road-vehicle regulations, human stature), not class means: a real object never exceeds them,
// so the filter cannot reject one for its size.
#pragma once

#include <limits>

#include "zopp/core/taxonomy.hpp"

namespace zopp::lift {

struct ClassExtent {
    double height_m = std::numeric_limits<double>::infinity();
    /// The diagonal of the footprint: the widest the object can appear across the line of sight.
    double diagonal_m = std::numeric_limits<double>::infinity();
};

/// The bound for a thing class; infinite (no bound) for classes attached to structures of any
/// size (sign, traffic light, pole) and for stuff.
[[nodiscard]] ClassExtent max_class_extent(core::ClassId id);

}  // namespace zopp::lift
