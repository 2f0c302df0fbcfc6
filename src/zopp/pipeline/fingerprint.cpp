// SPDX-License-Identifier: MIT
#include "zopp/pipeline/fingerprint.hpp"

#include <cstdio>

#include "zopp/io/atomic_file.hpp"

namespace zopp::pipeline {

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed) {
    std::uint64_t hash = seed;
    for (const char c : bytes) {
        hash ^= static_cast<std::uint8_t>(c);
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

std::string hex64(std::uint64_t value) {
    char buffer[17];
    std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(value));
    return buffer;
}

std::string sequence_fingerprint(const std::filesystem::path& sequence) {
    std::uint64_t hash = fnv1a64(io::read_file_text(sequence / "sequence.json"));
    hash = fnv1a64(io::read_file_text(sequence / "poses.json"), hash);
    return hex64(hash);
}

}  // namespace zopp::pipeline
