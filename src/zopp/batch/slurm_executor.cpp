// SPDX-License-Identifier: MIT
// The Slurm executor: one job-array script (OUT/slurm/batch.sbatch), submitted with
// `sbatch --array` over the jobs to run, then followed with squeue until no task is left. A
// task that left the queue without finishing its record (scancel, preemption, a lost node) is
// marked failed with what sacct, or scontrol where there is no accounting database, says.
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "zopp/batch/executors.hpp"
#include "zopp/batch/job.hpp"
#include "zopp/batch/process.hpp"
#include "zopp/batch/shell_quote.hpp"
#include "zopp/io/atomic_file.hpp"

namespace zopp::batch {
namespace {

namespace fs = std::filesystem;

std::string first_line(const std::string& text) {
    const std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? "(no output)" : line;
}

// Options that land on the sbatch command line: plain tokens only (they are also written as
// #SBATCH lines, which sbatch, not a shell, reads).
void check_token(const std::string& value, const char* option) {
    for (const char c : value) {
        const bool ok = std::isalnum(static_cast<unsigned char>(c)) ||
                        std::string(":-_.,=+").find(c) != std::string::npos;
        if (!ok)
            throw std::invalid_argument(std::string(option) + ": '" + value +
                                        "' has a character Slurm does not take there");
    }
}

std::string array_list(const std::vector<std::size_t>& indices) {
    std::string list;
    for (const std::size_t i : indices)
        list += (list.empty() ? "" : ",") + std::to_string(i);
    return list;
}

// The task ids (array indices) of job_id still in the queue, with their states.
// unsplit: some line names a range of tasks ("[2-3]"), so which ones are queued is unknown.
std::map<std::size_t, std::string> queued_tasks(const std::string& job_id,
                                                bool& ok,
                                                bool& unsplit) {
    const CommandResult r = run_command({"squeue", "-h", "-r", "-j", job_id, "-o", "%K %T"});
    std::map<std::size_t, std::string> tasks;
    // squeue fails for a job id the controller has forgotten: nothing of it is queued then.
    ok = r.exit_status == 0 || r.err.find("Invalid job id") != std::string::npos;
    std::istringstream lines(r.out);
    std::string index, state;
    while (lines >> index >> state) {
        if (index.find_first_not_of("0123456789") == std::string::npos) {
            tasks[std::stoul(index)] = state;
        } else {
            unsplit = true;
        }
    }
    return tasks;
}

// How an array task ended, from sacct, or scontrol when accounting is off.
std::string task_end(const std::string& job_id, std::size_t index) {
    const std::string task = job_id + "_" + std::to_string(index);
    const CommandResult acct =
        run_command({"sacct", "-n", "-P", "-X", "-j", task, "-o", "State,ExitCode"});
    if (acct.exit_status == 0 && !acct.out.empty()) return "slurm: " + first_line(acct.out);
    const CommandResult show = run_command({"scontrol", "-o", "show", "job", task});
    std::string state, exit_code;
    std::istringstream words(show.out);
    for (std::string word; words >> word;) {
        if (word.rfind("JobState=", 0) == 0) state = word.substr(9);
        if (word.rfind("ExitCode=", 0) == 0) exit_code = word.substr(9);
    }
    if (state.empty()) return "slurm: task " + task + " left the queue without finishing";
    return "slurm: task " + task + " " + state + " (exit code " + exit_code + ")";
}

std::string submit(const fs::path& script,
                   const fs::path& out,
                   const std::vector<std::size_t>& indices) {
    std::vector<std::string> command = {"sbatch", "--parsable", "--array=" + array_list(indices)};
    // Slurm's own messages (CANCELLED, TIME LIMIT) go here; the job's output to logs/NAME.log.
    command.push_back("--output=" +
                      slurm_filename_escape((out / "logs" / "slurm-%A_%a.out").string()));
    command.push_back(script.string());
    const CommandResult r = run_command(command);
    if (r.exit_status != 0)
        throw std::runtime_error("sbatch refused the job array: " + first_line(r.err + r.out));
    const std::string id = first_line(r.out).substr(0, r.out.find_first_of(";\n"));
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error("sbatch printed no job id: " + first_line(r.out));
    return id;
}

}  // namespace

std::string sbatch_script(const std::vector<std::string>& job_names,
                          const fs::path& out,
                          const fs::path& zopp,
                          const SlurmOptions& options) {
    check_token(options.mem, "--mem");
    check_token(options.time, "--time");
    check_token(options.partition, "--partition");
    check_token(options.gres, "--gres");
    check_token(options.account, "--account");
    std::string s = "#!/bin/bash\n# zopp batch: one array task per sequence (docs/batch.md).\n";
    s += "#SBATCH --job-name=zopp-batch\n";
    s += "#SBATCH --cpus-per-task=" + std::to_string(options.cpus_per_task) + "\n";
    s += "#SBATCH --mem=" + options.mem + "\n#SBATCH --time=" + options.time + "\n";
    if (!options.partition.empty()) s += "#SBATCH --partition=" + options.partition + "\n";
    if (!options.gres.empty()) s += "#SBATCH --gres=" + options.gres + "\n";
    if (!options.account.empty()) s += "#SBATCH --account=" + options.account + "\n";
    s += "set -eu\n";
    s += "zopp=" + shell_quote(zopp.string()) + "\n";
    s += "out=" + shell_quote(out.string()) + "\n";
    s += "names=(\n";
    for (const std::string& name : job_names)
        s += "  " + shell_quote(name) + "\n";
    s += ")\n";
    s += "name=${names[$SLURM_ARRAY_TASK_ID]}\n";
    s += "mkdir -p \"$out/logs\"\n";
    s += "exec \"$zopp\" batch --out \"$out\" --job \"$name\" --threads "
         "\"${SLURM_CPUS_PER_TASK:-1}\" "
         ">>\"$out/logs/$name.log\" 2>&1\n";
    return s;
}

void run_slurm(const Manifest& manifest,
               const fs::path& out,
               const std::vector<std::string>& names,
               const SlurmOptions& options,
               BatchTracker& tracker) {
    std::vector<std::string> all_names;
    std::map<std::string, std::size_t> index_of;
    for (const BatchJob& job : manifest.jobs) {
        index_of[job.name] = all_names.size();
        all_names.push_back(job.name);
    }
    const fs::path script = out / "slurm" / "batch.sbatch";
    io::write_text_atomic(script, sbatch_script(all_names, out, self_executable(), options));
    std::vector<std::size_t> indices;
    for (const std::string& name : names)
        if (!lock_is_held(job_lock_file(out, name))) indices.push_back(index_of.at(name));
    if (indices.empty()) return;
    fs::create_directories(out / "logs");
    const std::string job_id = submit(script, out, indices);
    io::write_text_atomic(out / "slurm" / "last_job_id", job_id + "\n");
    std::fprintf(stderr, "batch: submitted job array %s (%zu tasks) from %s\n", job_id.c_str(),
                 indices.size(), script.c_str());
    std::set<std::size_t> open(indices.begin(), indices.end());
    int failures = 0;
    while (!open.empty()) {
        std::this_thread::sleep_for(std::chrono::duration<double>(options.poll_s));
        bool ok = false, unsplit = false;
        const std::map<std::size_t, std::string> queued = queued_tasks(job_id, ok, unsplit);
        if (!ok) {
            // A controller restart or a busy controller: keep following, up to a limit.
            if (++failures >= 30) throw std::runtime_error("squeue kept failing: is slurmctld up?");
            continue;
        }
        failures = 0;
        for (auto it = open.begin(); it != open.end();) {
            if (queued.contains(*it) || unsplit) {
                ++it;
                continue;
            }
            mark_died(out, all_names[*it], task_end(job_id, *it));
            it = open.erase(it);
        }
        tracker.update();
    }
}

}  // namespace zopp::batch
