// SPDX-License-Identifier: MIT
// Colours: one per taxonomy class (things saturated, stuff muted, so objects stand out), and a
// stable distinct colour per instance id.
#pragma once

#include <array>
#include <cstdint>

#include "zopp/core/taxonomy.hpp"

namespace zopp::render {

using Rgb = std::array<std::uint8_t, 3>;

[[nodiscard]] Rgb class_color(core::ClassId id);
/// Golden-ratio hues: neighbouring ids get far-apart colours; 0 is grey.
[[nodiscard]] Rgb instance_color(std::uint32_t id);
/// Turbo-like ramp from near (red) to far (blue) over [0, max_m].
[[nodiscard]] Rgb depth_color(double depth_m, double max_m);

}  // namespace zopp::render
