// SPDX-License-Identifier: MIT
#include "zopp/batch/job_status.hpp"

#include <exception>

#include "zopp/io/json_fields.hpp"

namespace zopp::batch {
namespace {

using io::Json;
constexpr const char* kJobFormat = "zopp-batch-job/1";

JobState parse_state(const std::string& text) {
    for (JobState s : {JobState::pending, JobState::running, JobState::done, JobState::failed})
        if (text == state_name(s)) return s;
    throw std::runtime_error("unknown state '" + text + "'");
}

}  // namespace

const char* state_name(JobState state) {
    switch (state) {
        case JobState::pending:
            return "pending";
        case JobState::running:
            return "running";
        case JobState::done:
            return "done";
        case JobState::failed:
            return "failed";
    }
    return "pending";
}

std::filesystem::path job_status_file(const std::filesystem::path& out, const std::string& name) {
    return out / "jobs" / (name + ".json");
}

JobStatus read_job_status(const std::filesystem::path& out, const std::string& name) {
    const std::filesystem::path file = job_status_file(out, name);
    JobStatus status;
    if (!std::filesystem::exists(file)) return status;
    try {
        const Json j = io::load_json_file(file, kJobFormat);
        status.state = parse_state(j.at("state").get<std::string>());
        status.stage = j.value("stage", "");
        status.attempts = j.value("attempts", 0);
        status.host = j.value("host", "");
        status.pid = j.value("pid", 0);
        status.started_unix_s = j.value("started_unix_s", 0.0);
        status.finished_unix_s = j.value("finished_unix_s", 0.0);
        status.seconds = j.value("seconds", 0.0);
        status.stage_seconds = j.value("stage_seconds", std::map<std::string, double>{});
        status.stage_peak_rss_bytes =
            j.value("stage_peak_rss_bytes", std::map<std::string, std::uint64_t>{});
        status.peak_rss_bytes = j.value("peak_rss_bytes", std::uint64_t{0});
        status.frames = j.value("frames", std::uint64_t{0});
        status.error = j.value("error", "");
    } catch (const std::exception& error) {
        status = {};
        status.state = JobState::failed;
        status.error = file.string() + ": unreadable job record: " + error.what();
    }
    return status;
}

void write_job_status(const std::filesystem::path& out,
                      const std::string& name,
                      const JobStatus& status) {
    const Json j = {{"format", kJobFormat},
                    {"name", name},
                    {"state", state_name(status.state)},
                    {"stage", status.stage},
                    {"attempts", status.attempts},
                    {"host", status.host},
                    {"pid", status.pid},
                    {"started_unix_s", status.started_unix_s},
                    {"finished_unix_s", status.finished_unix_s},
                    {"seconds", status.seconds},
                    {"stage_seconds", status.stage_seconds},
                    {"stage_peak_rss_bytes", status.stage_peak_rss_bytes},
                    {"peak_rss_bytes", status.peak_rss_bytes},
                    {"frames", status.frames},
                    {"error", status.error}};
    io::write_json_atomic(job_status_file(out, name), j);
}

}  // namespace zopp::batch
