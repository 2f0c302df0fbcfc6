// SPDX-License-Identifier: MIT
#include "zopp/batch/status.hpp"

#include <cstdio>

#include "zopp/io/json_fields.hpp"

namespace zopp::batch {
namespace {

std::string duration_text(double seconds) {
    char text[32];
    const long s = static_cast<long>(seconds + 0.5);
    if (s >= 3600) {
        std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, s / 60 % 60);
    } else if (s >= 60) {
        std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
    } else {
        std::snprintf(text, sizeof(text), "%lds", s);
    }
    return text;
}

}  // namespace

std::vector<NamedStatus> read_statuses(const Manifest& manifest, const std::filesystem::path& out) {
    std::vector<NamedStatus> statuses;
    for (const BatchJob& job : manifest.jobs)
        statuses.push_back({job.name, read_job_status(out, job.name)});
    return statuses;
}

StateCounts count_states(const std::vector<NamedStatus>& statuses) {
    StateCounts counts;
    for (const NamedStatus& s : statuses) {
        switch (s.status.state) {
            case JobState::pending:
                ++counts.pending;
                break;
            case JobState::running:
                ++counts.running;
                break;
            case JobState::done:
                ++counts.done;
                break;
            case JobState::failed:
                ++counts.failed;
                break;
        }
    }
    return counts;
}

void write_batch_status(const std::filesystem::path& out,
                        const std::vector<NamedStatus>& statuses) {
    nlohmann::json sequences = nlohmann::json::object();
    for (const NamedStatus& s : statuses) {
        const JobStatus& j = s.status;
        sequences[s.name] = {{"state", state_name(j.state)},
                             {"stage", j.stage},
                             {"attempts", j.attempts},
                             {"host", j.host},
                             {"started_unix_s", j.started_unix_s},
                             {"finished_unix_s", j.finished_unix_s},
                             {"seconds", j.seconds},
                             {"stage_seconds", j.stage_seconds},
                             {"peak_rss_bytes", j.peak_rss_bytes},
                             {"stage_peak_rss_bytes", j.stage_peak_rss_bytes},
                             {"frames", j.frames},
                             {"error", j.error}};
    }
    const StateCounts c = count_states(statuses);
    io::write_json_atomic(
        out / "status.json",
        {{"format", "zopp-batch-status/1"},
         {"counts",
          {{"pending", c.pending}, {"running", c.running}, {"done", c.done}, {"failed", c.failed}}},
         {"sequences", sequences}});
}

std::string format_status_table(const std::vector<NamedStatus>& statuses) {
    std::string out;
    char line[640];
    std::snprintf(line, sizeof(line), "%-24s %-8s %-10s %6s %9s %9s %4s  %s\n", "sequence", "state",
                  "stage", "frames", "seconds", "peak MiB", "try", "error");
    out += line;
    for (const NamedStatus& s : statuses) {
        const JobStatus& j = s.status;
        std::snprintf(line, sizeof(line), "%-24s %-8s %-10s %6llu %9.1f %9.0f %4d  %s\n",
                      s.name.c_str(), state_name(j.state), j.stage.empty() ? "-" : j.stage.c_str(),
                      static_cast<unsigned long long>(j.frames), j.seconds,
                      static_cast<double>(j.peak_rss_bytes) / (1 << 20), j.attempts,
                      j.error.substr(0, 300).c_str());
        out += line;
    }
    const StateCounts c = count_states(statuses);
    std::snprintf(line, sizeof(line),
                  "%zu sequences: %zu done, %zu failed, %zu running, %zu pending\n",
                  statuses.size(), c.done, c.failed, c.running, c.pending);
    return out + line;
}

double eta_seconds(const StateCounts& counts, std::size_t finished_at_start, double elapsed_s) {
    const std::size_t finished = counts.done + counts.failed;
    const std::size_t finished_now =
        finished > finished_at_start ? finished - finished_at_start : 0;
    if (finished_now == 0) return -1.0;
    const double remaining = static_cast<double>(counts.pending + counts.running);
    return remaining * elapsed_s / static_cast<double>(finished_now);
}

std::string progress_line(const StateCounts& counts, std::size_t total, double eta_s) {
    constexpr int kWidth = 24;
    const std::size_t finished = counts.done + counts.failed;
    const int filled = total == 0 ? kWidth : static_cast<int>(kWidth * finished / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    char line[200];
    std::snprintf(line, sizeof(line),
                  "batch [%s] %zu/%zu  done %zu  failed %zu  running %zu  ETA %s", bar.c_str(),
                  finished, total, counts.done, counts.failed, counts.running,
                  eta_s < 0 ? "?" : duration_text(eta_s).c_str());
    return line;
}

}  // namespace zopp::batch
