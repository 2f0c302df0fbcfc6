// SPDX-License-Identifier: MIT
// Runs the real zopp binary for command-line tests.
#pragma once

#include <string>

#include "support/temp_dir.hpp"

namespace zopp::test {

struct CliResult {
    int status = -1;  ///< exit status (-1 if killed by a signal)
    std::string out;
    std::string err;
};

/// Runs `zopp ARGUMENTS` with no standard input, its output captured in files under dir.
[[nodiscard]] CliResult run_zopp(const TempDir& dir, const std::string& arguments);

}  // namespace zopp::test
