// SPDX-License-Identifier: MIT
// zopp export: a run's boxes (and per-point labels, points) in the formats other tools read.
// One writer per format (writers.hpp), all from ExportRun; docs/exports.md has each format's
// frame, box origin, size order and yaw convention.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "zopp/io/export/export_run.hpp"

namespace zopp::io::exports {

struct ExportFormat {
    std::string name;
    std::string summary;  ///< one line for --help
    void (*write)(const ExportRun&,
                  const ExportOptions&,
                  const std::filesystem::path&,
                  const ExportProgress&);
};

/// Every format, in --help order.
[[nodiscard]] const std::vector<ExportFormat>& export_formats();

/// The names --to accepts: every format's, and "all".
[[nodiscard]] std::vector<std::string> export_format_names();

/// Writes the formats (a list of names; "all" = every format) into out, which must not exist or
/// be empty. One format is written into out itself, several into out/<format>/. The folder is
/// written as a temporary sibling renamed at the end, so a failed export leaves nothing.
void export_run(const ExportRun& run,
                const std::vector<std::string>& formats,
                const ExportOptions& options,
                const std::filesystem::path& out,
                const ExportProgress& progress = {});

}  // namespace zopp::io::exports
