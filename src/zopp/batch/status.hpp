// SPDX-License-Identifier: MIT
// The batch's state: OUT/status.json (zopp-batch-status/1), one entry per sequence gathered
// from the jobs' records, the table `zopp batch --status` prints, and the progress line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/batch/job_status.hpp"
#include "zopp/batch/manifest.hpp"

namespace zopp::batch {

struct NamedStatus {
    std::string name;
    JobStatus status;
};

struct StateCounts {
    std::size_t pending = 0, running = 0, done = 0, failed = 0;
};

[[nodiscard]] std::vector<NamedStatus> read_statuses(const Manifest& manifest,
                                                     const std::filesystem::path& out);
[[nodiscard]] StateCounts count_states(const std::vector<NamedStatus>& statuses);

/// Writes OUT/status.json atomically.
void write_batch_status(const std::filesystem::path& out, const std::vector<NamedStatus>& statuses);

/// The per-sequence table and a summary line.
[[nodiscard]] std::string format_status_table(const std::vector<NamedStatus>& statuses);

/// Seconds left at this session's pace: the unfinished jobs (pending and running) times the
/// elapsed time per job finished since the session started (finished_at_start were finished
/// before it); -1 (unknown) until one has finished.
[[nodiscard]] double eta_seconds(const StateCounts& counts,
                                 std::size_t finished_at_start,
                                 double elapsed_s);

/// "batch [#####.....] 12/20  done 10  failed 2  running 4  ETA 1m05s": eta_s < 0 prints "?".
[[nodiscard]] std::string progress_line(const StateCounts& counts, std::size_t total, double eta_s);

}  // namespace zopp::batch
