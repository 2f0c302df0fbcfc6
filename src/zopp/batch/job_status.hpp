// SPDX-License-Identifier: MIT
// A job's record, OUT/jobs/NAME.json (zopp-batch-job/1, docs/batch.md): written atomically by
// the job itself as it goes (state, stage, timings, peak memory, error line), and by the batch
// driver only for a job that died without saying how it ended (killed, node lost).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace zopp::batch {

enum class JobState { pending, running, done, failed };

[[nodiscard]] const char* state_name(JobState state);

struct JobStatus {
    JobState state = JobState::pending;
    std::string stage;  ///< the stage running, or the one that failed ("convert", ...)
    int attempts = 0;   ///< how many times the job was started
    std::string host;   ///< where the last attempt ran
    int pid = 0;
    double started_unix_s = 0;                                  ///< last attempt
    double finished_unix_s = 0;                                 ///< last attempt, 0 while running
    double seconds = 0;                                         ///< wall time of the last attempt
    std::map<std::string, double> stage_seconds;                ///< of the stages this attempt ran
    std::map<std::string, std::uint64_t> stage_peak_rss_bytes;  ///< peak RSS once each stage ended
    std::uint64_t peak_rss_bytes = 0;                           ///< of the last attempt's process
    std::uint64_t frames = 0;                                   ///< of the sequence, once known
    std::string error;                                          ///< one line, when failed
};

[[nodiscard]] std::filesystem::path job_status_file(const std::filesystem::path& out,
                                                    const std::string& name);

/// The job's record, or a pending one if it has none yet. An unreadable record (a disk that
/// filled mid-write cannot leave one: writes are atomic) reads as failed with the reason.
[[nodiscard]] JobStatus read_job_status(const std::filesystem::path& out, const std::string& name);
void write_job_status(const std::filesystem::path& out,
                      const std::string& name,
                      const JobStatus& status);

}  // namespace zopp::batch
