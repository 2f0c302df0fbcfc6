// SPDX-License-Identifier: MIT
#include "zopp/batch/batch.hpp"

#include <stdexcept>

#include "zopp/batch/batch_record.hpp"
#include "zopp/batch/executors.hpp"
#include "zopp/batch/job.hpp"
#include "zopp/batch/process.hpp"
#include "zopp/io/error.hpp"

namespace zopp::batch {
namespace {

namespace fs = std::filesystem;

// The jobs this invocation runs; each is marked pending until its process says otherwise.
std::vector<std::string> jobs_to_run(const Manifest& manifest, const fs::path& out, bool resume) {
    std::vector<std::string> names;
    for (const BatchJob& job : manifest.jobs) {
        JobStatus status = read_job_status(out, job.name);
        if (resume && status.state == JobState::done) continue;
        names.push_back(job.name);
        if (lock_is_held(job_lock_file(out, job.name))) continue;  // running: leave its record
        status.state = JobState::pending;
        status.error.clear();
        write_job_status(out, job.name, status);
    }
    return names;
}

}  // namespace

std::vector<NamedStatus> run_batch(const BatchOptions& options) {
    if (options.executor != "local" && options.executor != "slurm")
        throw std::invalid_argument("--executor: expected local or slurm, got '" +
                                    options.executor + "'");
    const fs::path out = fs::absolute(options.out).lexically_normal();
    Manifest manifest;
    if (options.manifest.empty()) {
        if (!options.resume)
            throw std::invalid_argument("zopp batch needs MANIFEST (or --resume, --status)");
        manifest = read_batch_record(out);  // --resume alone: the batch as it was submitted
    } else {
        manifest = read_manifest(options.manifest);
    }
    fs::create_directories(out);
    write_batch_record(out, manifest);
    const std::vector<std::string> names = jobs_to_run(manifest, out, options.resume);
    BatchTracker tracker(manifest, out, options.terminal);
    if (options.executor == "local") {
        run_local(manifest, out, names, options.local, tracker);
    } else {
        run_slurm(manifest, out, names, options.slurm, tracker);
    }
    tracker.finish();
    return tracker.statuses();
}

std::vector<NamedStatus> batch_status(const fs::path& out) {
    const Manifest manifest = read_batch_record(out);
    return read_statuses(manifest, out);
}

}  // namespace zopp::batch
