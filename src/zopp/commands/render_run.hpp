// SPDX-License-Identifier: MIT
// zopp render: pictures of a sequence's ground truth and, when a run is given, of the run's
// predictions beside them, plus a static HTML report (DIR/index.html).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace zopp::commands {

struct RenderOptions {
    std::filesystem::path sequence;
    std::optional<std::filesystem::path> run;
    std::filesystem::path out;
    std::vector<std::size_t> frames;  ///< empty: every frame
    bool show_progress = false;
};

struct RenderReport {
    std::size_t images = 0;
    std::filesystem::path index_html;
};

/// Parses "0,5,10-20" into sorted unique frame indices below frame_count. Throws
/// std::invalid_argument (a usage error) on bad syntax or an out-of-range frame.
[[nodiscard]] std::vector<std::size_t> parse_frame_list(const std::string& text,
                                                        std::size_t frame_count);

/// Throws io::InputError for bad input (including a run made from another sequence).
[[nodiscard]] RenderReport render_run(const RenderOptions& options);

}  // namespace zopp::commands
