// SPDX-License-Identifier: MIT
// Angle helpers shared by boxes, headings and yaw fits.
#pragma once

#include <cmath>
#include <numbers>

namespace zopp::core {

/// Wraps an angle into (-pi, pi], the heading convention of docs/conventions.md.
[[nodiscard]] inline double wrap_angle_rad(double angle_rad) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    double wrapped = std::fmod(angle_rad, kTwoPi);  // (-2pi, 2pi)
    if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
    if (wrapped > std::numbers::pi) wrapped -= kTwoPi;
    return wrapped;
}

}  // namespace zopp::core
