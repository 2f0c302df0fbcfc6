// SPDX-License-Identifier: MIT
#include "zopp/batch/job.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <sys/resource.h>
#include <unistd.h>

#include "zopp/batch/batch_record.hpp"
#include "zopp/batch/job_status.hpp"
#include "zopp/batch/process.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/config.hpp"
#include "zopp/pipeline/runner.hpp"
#include "zopp/pipeline/stages.hpp"

namespace zopp::batch {
namespace {

namespace fs = std::filesystem;

std::string host_name() {
    char name[256] = {};
    return gethostname(name, sizeof(name) - 1) == 0 ? std::string(name) : std::string("?");
}

std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

// A writer killed mid-write leaves its temporary (io::write_file_atomic: ".NAME.tmp-PID-N"
// beside NAME). The job holds its lock, so any such file in its run folder is a leftover: remove
// it, so a resumed run's folder holds what an uninterrupted one would.
void remove_stale_temporaries(const fs::path& run_dir) {
    if (!fs::is_directory(run_dir)) return;
    std::vector<fs::path> stale;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(run_dir)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_regular_file() && name.starts_with('.') &&
            name.find(".tmp-") != std::string::npos)
            stale.push_back(entry.path());
    }
    for (const fs::path& path : stale) {
        std::fprintf(stderr, "batch: removing %s (left by a killed writer)\n", path.c_str());
        fs::remove(path);
    }
}

// The job's steps; status is updated (and written) as each one ends.
void run_steps(const Manifest& manifest,
               const BatchJob& job,
               const JobOptions& options,
               JobStatus& status) {
    const fs::path sequence = job_sequence(job, options.out);
    if (job.convert && !fs::exists(sequence / "sequence.json")) {
        status.stage = "convert";
        write_job_status(options.out, job.name, status);
        const auto start = std::chrono::steady_clock::now();
        // convert builds a temporary sibling and renames it: a killed job leaves no half folder.
        const io::ConvertReport report =
            io::convert_dataset(job.convert->dataset, job.convert->input, sequence);
        for (const std::string& note : report.notes)
            std::fprintf(stderr, "convert: %s\n", note.c_str());
        status.stage_seconds["convert"] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        status.stage_peak_rss_bytes["convert"] = peak_rss_bytes();
    }
    status.frames = io::SequenceReader(sequence).frame_count();
    const auto stages = pipeline::make_stages();
    std::vector<const pipeline::Stage*> order;
    for (const auto& stage : stages)
        order.push_back(stage.get());
    pipeline::RunOptions run;
    std::optional<fs::path> config_file;
    if (!manifest.config.empty()) config_file = manifest.config;
    run.config =
        pipeline::resolve_config(pipeline::default_run_config(), config_file, manifest.overrides);
    run.sequence = sequence;
    run.out = job_run(job, options.out);
    remove_stale_temporaries(run.out);
    run.threads = options.threads;
    status.stage = std::string(order.front()->name());
    write_job_status(options.out, job.name, status);
    std::size_t next = 1;
    (void)pipeline::run_pipeline(order, run, [&](const pipeline::StageOutcome& outcome) {
        std::fprintf(stderr, "%-10s %s\n", outcome.name.c_str(),
                     outcome.reused ? "kept from the last run"
                                    : (std::to_string(outcome.seconds) + " s").c_str());
        if (!outcome.reused) {
            status.stage_seconds[outcome.name] = outcome.seconds;
            status.stage_peak_rss_bytes[outcome.name] = peak_rss_bytes();
        }
        status.stage = next < order.size() ? std::string(order[next]->name()) : "";
        ++next;
        status.peak_rss_bytes = peak_rss_bytes();
        write_job_status(options.out, job.name, status);
    });
}

}  // namespace

fs::path job_lock_file(const fs::path& out, const std::string& name) {
    return out / "jobs" / (name + ".lock");
}

fs::path job_log_file(const fs::path& out, const std::string& name) {
    return out / "logs" / (name + ".log");
}

std::uint64_t peak_rss_bytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // ru_maxrss is in KiB on Linux
}

double unix_now_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

int run_job(const JobOptions& options) {
    const Manifest manifest = read_batch_record(options.out);
    const BatchJob& job = find_job(manifest, options.out, options.name);
    const fs::path lock = job_lock_file(options.out, job.name);
    if (!take_lock(lock))
        throw io::InputError(lock, "job '" + job.name + "' is running already (its lock is held)");
    JobStatus status = read_job_status(options.out, job.name);
    status.state = JobState::running;
    status.attempts += 1;
    status.host = host_name();
    status.pid = static_cast<int>(getpid());
    status.started_unix_s = unix_now_s();
    status.finished_unix_s = 0;
    status.stage_seconds.clear();
    status.stage_peak_rss_bytes.clear();
    status.error.clear();
    write_job_status(options.out, job.name, status);
    const auto start = std::chrono::steady_clock::now();
    int exit_status = 0;
    try {
        run_steps(manifest, job, options, status);
        status.state = JobState::done;
    } catch (const std::exception& error) {
        // Bad input, a full disk, out of memory: the job failed, its record says why, and the
        // files it finished stay valid for --resume (every write is atomic).
        status.state = JobState::failed;
        status.error = one_line(error.what());
        std::fprintf(stderr, "zopp: error: %s\n", status.error.c_str());
        exit_status = 1;
    }
    status.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    status.finished_unix_s = unix_now_s();
    status.peak_rss_bytes = peak_rss_bytes();
    write_job_status(options.out, job.name, status);
    return exit_status;
}

}  // namespace zopp::batch
