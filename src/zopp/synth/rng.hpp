// SPDX-License-Identifier: MIT
// Deterministic random numbers. The standard distributions (std::uniform_real_distribution,
// std::normal_distribution) are implementation-defined, so the same seed would give other worlds
// with another standard library; these helpers are ours and give the same bits everywhere.
//
// Two kinds: Rng, a xoshiro256** stream for sequential draws (world generation), and hash_*,
// counter-based draws keyed by (seed, frame, ray, ...) for per-ray noise, so that results do not
// depend on which thread computes which ray.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "zopp/core/hash.hpp"

namespace zopp::synth {

/// One SplitMix64 step (the shared mixer of zopp/core/hash.hpp).
using core::mix64;

/// A key from several counters: mix64 chained over the values.
[[nodiscard]] constexpr std::uint64_t hash_key(std::uint64_t a,
                                               std::uint64_t b = 0,
                                               std::uint64_t c = 0,
                                               std::uint64_t d = 0) {
    return mix64(mix64(mix64(mix64(a) ^ b) ^ c) ^ d);
}

/// Uniform in [0, 1) from the top 53 bits of a 64-bit value.
[[nodiscard]] constexpr double unit_double(std::uint64_t bits) {
    return static_cast<double>(bits >> 11U) * 0x1.0p-53;
}

/// Uniform in [0, 1) for a key.
[[nodiscard]] constexpr double hash_uniform(std::uint64_t key) {
    return unit_double(mix64(key));
}

/// Standard normal for a key (Box-Muller on two derived uniforms).
[[nodiscard]] inline double hash_normal(std::uint64_t key) {
    const double u1 = 1.0 - unit_double(mix64(key));  // (0, 1]: log is finite
    const double u2 = unit_double(mix64(key ^ 0xD1B54A32D192ED03ULL));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// A cheap near-normal for a key: the Irwin-Hall sum of four uniforms, scaled to unit variance.
/// Bounded to +-3.46 (no transcendental functions: it is drawn for every ray and pixel).
[[nodiscard]] constexpr double hash_normal_fast(std::uint64_t key) {
    const std::uint64_t a = mix64(key);
    const std::uint64_t b = mix64(a);
    // Four 16-bit uniforms from each of two words.
    double sum = 0.0;
    for (const std::uint64_t w : {a, b}) {
        for (unsigned shift = 0; shift < 64; shift += 32) {
            sum += static_cast<double>((w >> shift) & 0xFFFFU) * 0x1.0p-16;
        }
    }
    return (sum - 2.0) * 1.7320508075688772;  // sqrt(12 / 4)
}

/// xoshiro256** (Blackman and Vigna), seeded through SplitMix64 as its authors recommend.
class Rng {
  public:
    explicit Rng(std::uint64_t seed) {
        std::uint64_t x = seed;
        for (std::uint64_t& word : state_) {
            x += 0x9E3779B97F4A7C15ULL;
            word = mix64(x);
        }
    }

    std::uint64_t next() {
        const std::uint64_t result = rotl(state_[1] * 5U, 7) * 9U;
        const std::uint64_t t = state_[1] << 17U;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = rotl(state_[3], 45);
        return result;
    }

    /// Uniform in [0, 1).
    double uniform() { return unit_double(next()); }
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Uniform integer in [0, n) (n > 0), from a 53-bit uniform: unbiased enough for the small
    /// n used here.
    std::uint64_t below(std::uint64_t n) {
        const auto k = static_cast<std::uint64_t>(uniform() * static_cast<double>(n));
        return k < n ? k : n - 1;
    }
    /// True with probability p.
    bool chance(double p) { return uniform() < p; }
    /// Normal with the given mean and standard deviation (Box-Muller, one value per call).
    double normal(double mean, double sd) {
        const double u1 = 1.0 - uniform();
        const double u2 = uniform();
        return mean + sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    /// A sign, +1 or -1 with equal probability.
    double sign() { return chance(0.5) ? 1.0 : -1.0; }

  private:
    static constexpr std::uint64_t rotl(std::uint64_t x, int k) {
        return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
    }
    std::uint64_t state_[4]{};
};

}  // namespace zopp::synth
