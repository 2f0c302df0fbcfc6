// SPDX-License-Identifier: MIT
// Test support: several sequences (and their runs) joined into one sequence folder (and one run
// folder), frames renumbered one after another and track ids kept apart. A single `zopp eval`
// over the joined folders is what pooled dataset metrics must equal.
#pragma once

#include <filesystem>
#include <vector>

namespace zopp::test {

void concatenate_sequences(const std::vector<std::filesystem::path>& sequences,
                           const std::vector<std::filesystem::path>& runs,
                           const std::filesystem::path& joined_sequence,
                           const std::filesystem::path& joined_run);

}  // namespace zopp::test
