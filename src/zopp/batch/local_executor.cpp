// SPDX-License-Identifier: MIT
// The local executor: up to N jobs at once, each a child `zopp batch --job`, started only while
// the running jobs' memory estimates plus the next one's stay under --max-memory.
#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <thread>
#include <unistd.h>

#include "zopp/batch/executors.hpp"
#include "zopp/batch/job.hpp"
#include "zopp/batch/memory_model.hpp"
#include "zopp/batch/process.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::batch {
namespace {

namespace fs = std::filesystem;

struct Running {
    std::string name;
    int pid = 0;  ///< 0: adopted (started by an earlier driver, still holding its lock)
    std::uint64_t estimate_bytes = 0;
};

std::uint64_t frames_of(const BatchJob& job, const fs::path& out) {
    try {
        return io::SequenceReader(job_sequence(job, out)).frame_count();
    } catch (const std::exception&) {
        return 0;  // not converted yet, or bad: the job itself will say
    }
}

MemoryModel measured_model(const std::vector<NamedStatus>& statuses) {
    std::vector<MemorySample> samples;
    for (const NamedStatus& s : statuses)
        if (s.status.state == JobState::done && s.status.peak_rss_bytes > 0)
            samples.push_back({s.status.frames, s.status.peak_rss_bytes});
    return fit_memory_model(samples);
}

std::string mib(std::uint64_t bytes) {
    return std::to_string(bytes >> 20) + " MiB";
}

void reap(const fs::path& out, std::vector<Running>& running) {
    for (auto it = running.begin(); it != running.end();) {
        bool ended = false;
        if (it->pid == 0) {
            ended = !lock_is_held(job_lock_file(out, it->name));
        } else if (const auto exit = poll_child(it->pid)) {
            ended = true;
            const std::string how = exit->signal != 0
                                        ? "killed by signal " + std::to_string(exit->signal)
                                        : "exited with status " + std::to_string(exit->exit_status);
            const std::string last = last_line(job_log_file(out, it->name));
            mark_died(out, it->name, "the job " + how + (last.empty() ? "" : ": " + last));
        }
        it = ended ? running.erase(it) : it + 1;
    }
}

}  // namespace

void mark_died(const fs::path& out, const std::string& name, const std::string& reason) {
    if (lock_is_held(job_lock_file(out, name))) return;
    JobStatus status = read_job_status(out, name);
    if (status.state == JobState::done || status.state == JobState::failed) return;
    status.state = JobState::failed;
    status.error = reason;
    write_job_status(out, name, status);
}

void run_local(const Manifest& manifest,
               const fs::path& out,
               const std::vector<std::string>& names,
               const LocalOptions& options,
               BatchTracker& tracker) {
    const int threads = std::max(1, options.threads);
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const std::size_t slots =
        static_cast<std::size_t>(options.jobs > 0 ? options.jobs : std::max(1, cores / threads));
    std::uint64_t max_memory = options.max_memory_bytes;
    if (max_memory == 0) {
        max_memory = static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) *
                     static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE)) / 10 * 8;
    }
    const fs::path zopp = self_executable();
    std::map<std::string, const BatchJob*> jobs;
    for (const BatchJob& job : manifest.jobs)
        jobs[job.name] = &job;
    std::deque<std::string> queue;
    std::vector<Running> running;
    for (const std::string& name : names) {
        // A job an earlier driver started (killed with kill -9 since) may still run: wait for it.
        if (lock_is_held(job_lock_file(out, name))) {
            running.push_back({name, 0, 0});
        } else {
            queue.push_back(name);
        }
    }
    while (!queue.empty() || !running.empty()) {
        reap(out, running);
        const MemoryModel model = measured_model(tracker.update());
        std::uint64_t used = 0;
        for (const Running& r : running)
            used += r.estimate_bytes;
        while (!queue.empty() && running.size() < slots) {
            const BatchJob& job = *jobs.at(queue.front());
            const std::uint64_t estimate =
                estimate_job_bytes(model, frames_of(job, out), options.job_memory_bytes);
            if (used + estimate > max_memory) {
                if (!running.empty()) break;  // wait for memory to free
                // Alone it would still not fit: never start it, say so.
                mark_died(out, job.name,
                          "not started: its estimated peak memory " + mib(estimate) +
                              " exceeds --max-memory " + mib(max_memory));
                queue.pop_front();
                continue;
            }
            fs::create_directories(job_log_file(out, job.name).parent_path());
            const int pid = spawn_logged({zopp.string(), "batch", "--out", out.string(), "--job",
                                          job.name, "--threads", std::to_string(threads)},
                                         job_log_file(out, job.name));
            running.push_back({job.name, pid, estimate});
            used += estimate;
            queue.pop_front();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    tracker.update();
}

}  // namespace zopp::batch
