// SPDX-License-Identifier: MIT
// The exit-status contract of docs/cli.md: 0 success, 1 bad input (one line on stderr
// naming the file and the problem), 2 usage error.
#pragma once

#include <functional>

namespace zopp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

/// Runs body, turning exceptions into one "zopp: error: ..." line and the matching status.
int run_guarded(const std::function<int()>& body);

}  // namespace zopp::cli
