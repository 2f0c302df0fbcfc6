// SPDX-License-Identifier: MIT
// Counter-based random numbers: every draw is a hash of its coordinates (seed, camera, frame,
// object, purpose), so results never depend on the order or thread in which they are drawn.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>

#include "zopp/core/hash.hpp"

namespace zopp::vision {

/// One SplitMix64 step (core/hash.hpp): the golden-ratio increment, then the finaliser.
using core::mix64;

/// The hash of a tuple of coordinates.
[[nodiscard]] constexpr std::uint64_t hash_key(std::initializer_list<std::uint64_t> parts) {
    std::uint64_t h = 0x5a0bb5f1e3c2d4a7ULL;
    for (const std::uint64_t part : parts)
        h = mix64(h ^ part);
    return h;
}

/// Uniform in [0, 1).
[[nodiscard]] constexpr double uniform01(std::uint64_t h) {
    return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// Standard normal (Box-Muller on two hashes of h).
[[nodiscard]] inline double gaussian(std::uint64_t h) {
    const double u1 = 1.0 - uniform01(mix64(h ^ 0x1234));  // (0, 1]
    const double u2 = uniform01(mix64(h ^ 0x5678));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace zopp::vision
