// SPDX-License-Identifier: MIT
// Content fingerprints for resume: a stage's outputs are reused only if the fingerprint of what
// produced them (sequence, config, upstream stages) is unchanged.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace zopp::pipeline {

/// 64-bit FNV-1a, continued from seed. Not cryptographic: it detects changes, not attacks.
[[nodiscard]] std::uint64_t fnv1a64(std::string_view bytes,
                                    std::uint64_t seed = 0xcbf29ce484222325ULL);

/// 16 hex digits.
[[nodiscard]] std::string hex64(std::uint64_t value);

/// The fingerprint of a sequence folder: its sequence.json and poses.json bytes. Frame files are
/// not read (that would cost a full pass over the data on every run).
[[nodiscard]] std::string sequence_fingerprint(const std::filesystem::path& sequence);

}  // namespace zopp::pipeline
