// SPDX-License-Identifier: MIT
// One job of a batch, in this process: convert the input when the manifest says so, then the
// pipeline's stages as `zopp run` runs them (same fingerprints, so a rerun keeps finished
// stages), recording state, stage, timings and peak memory in OUT/jobs/NAME.json as it goes.
// Both executors start `zopp batch --out OUT --job NAME`, which calls this.
#pragma once

#include <filesystem>
#include <string>

namespace zopp::batch {

struct JobOptions {
    std::filesystem::path out;  ///< the batch folder (with batch.json)
    std::string name;
    int threads = 0;  ///< recorded in run.json; main() sets the TBB limit
};

/// Returns 0 when the job is done, 1 when it failed (its record says why). Throws
/// io::InputError when it cannot start: no such job, or its lock is held (running elsewhere).
[[nodiscard]] int run_job(const JobOptions& options);

/// OUT/jobs/NAME.lock: held by the process running the job.
[[nodiscard]] std::filesystem::path job_lock_file(const std::filesystem::path& out,
                                                  const std::string& name);

/// OUT/logs/NAME.log: the job's output.
[[nodiscard]] std::filesystem::path job_log_file(const std::filesystem::path& out,
                                                 const std::string& name);

/// This process's peak resident set in bytes (getrusage).
[[nodiscard]] std::uint64_t peak_rss_bytes();

/// Seconds since the Unix epoch.
[[nodiscard]] double unix_now_s();

}  // namespace zopp::batch
