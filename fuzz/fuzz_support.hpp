// SPDX-License-Identifier: MIT
// What every libFuzzer harness shares: a private scratch folder per process (on /dev/shm when
// there is one), the fuzzed bytes written as the file a reader expects, and the one outcome
// allowed for bad input: io::InputError naming a file. Any other exception, a crash, a hang
// (-timeout) or an allocation past -malloc_limit_mb is a finding (scripts/fuzz.sh).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <string>

#include "zopp/io/error.hpp"

namespace zopp::fuzz {

/// This process's scratch folder, created on first use and removed at exit.
[[nodiscard]] const std::filesystem::path& scratch();

/// scratch()/name, emptied (removed and made again).
[[nodiscard]] std::filesystem::path fresh_folder(const std::string& name);

/// Writes bytes to path (parents made; a symlink there is replaced, never written through).
void write_input(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

/// The real sample folder ../shared/data/<relative>; exits with a message if it is absent.
[[nodiscard]] std::filesystem::path shared_sample(const std::string& relative);

/// target mirrors source: folders down to depth are real folders, everything else a symlink, so
/// that one file of a real sample can be replaced by the fuzzed bytes without touching the sample.
void link_tree(const std::filesystem::path& source, const std::filesystem::path& target, int depth);

/// Runs body. InputError is the contract for bad input (it must name a file); anything else
/// leaves the harness, which libFuzzer reports as a crash.
template <typename Body>
void expect_input_error(Body&& body) {
    try {
        body();
    } catch (const io::InputError& error) {
        if (error.file().empty()) std::abort();  // an error line must name the file
    }
}

}  // namespace zopp::fuzz
