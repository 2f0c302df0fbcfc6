// SPDX-License-Identifier: MIT
// SplitMix64 (Steele, Lea and Flood 2014; the constants of Vigna's public-domain version): the
// one 64-bit mixer of zopp. The hash tables of the occupancy stage probe with its finaliser;
// counter-based random numbers (synth, the vision oracle) draw with the full step, so that a
// draw is a pure function of its coordinates, whatever thread makes it.
#pragma once

#include <cstdint>

namespace zopp::core {

/// SplitMix64's finaliser: a bijective 64-bit mix with good avalanche.
[[nodiscard]] constexpr std::uint64_t splitmix64_finalize(std::uint64_t x) {
    x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31U);
}

/// One SplitMix64 step: the golden-ratio increment, then the finaliser.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) {
    return splitmix64_finalize(x + 0x9E3779B97F4A7C15ULL);
}

}  // namespace zopp::core
