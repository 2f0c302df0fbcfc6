// SPDX-License-Identifier: MIT
// Quoting for the sbatch script zopp writes: every path and name in it is a single-quoted
// word, so a name like `$(rm -rf ~)` or `it's "x"` is data, never code. Pure.
#pragma once

#include <string>
#include <string_view>

namespace zopp::batch {

/// 'text' with each ' written as '\'' (POSIX sh: nothing is special inside single quotes).
[[nodiscard]] std::string shell_quote(std::string_view text);

/// text with % doubled: Slurm expands %j, %a, ... in --output file names.
[[nodiscard]] std::string slurm_filename_escape(std::string_view text);

}  // namespace zopp::batch
