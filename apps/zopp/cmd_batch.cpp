// SPDX-License-Identifier: MIT
// zopp batch: many sequences through convert + run, on this machine or a Slurm cluster.
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>
#include <tbb/global_control.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/batch/batch.hpp"
#include "zopp/batch/job.hpp"
#include "zopp/batch/memory_model.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::cli {
namespace {

struct BatchArguments {
    batch::BatchOptions options;
    std::string max_memory;
    std::string job_memory = "2G";
    bool status = false;
    std::string job;  ///< internal: run this one job here (what each executor starts)
};

int print_status(const std::filesystem::path& out) {
    fmt::print("{}", batch::format_status_table(batch::batch_status(out)));
    return kExitOk;
}

int run_one_job(const BatchArguments& args) {
    // The batch command takes --threads itself (per job), so main() set no limit: set it here.
    const int threads = std::max(1, args.options.local.threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    return batch::run_job({args.options.out, args.job, threads}) == 0 ? kExitOk : kExitBadInput;
}

int run_batch_command(BatchArguments args) {
    if (args.status) return print_status(args.options.out);
    if (!args.job.empty()) return run_one_job(args);
    if (!args.max_memory.empty())
        args.options.local.max_memory_bytes =
            batch::parse_memory_size(args.max_memory, "--max-memory");
    args.options.local.job_memory_bytes = batch::parse_memory_size(args.job_memory, "--job-memory");
    args.options.terminal = pipeline::ProgressBar::stderr_is_terminal();
    const auto statuses = batch::run_batch(args.options);
    fmt::print("{}", batch::format_status_table(statuses));
    const batch::StateCounts counts = batch::count_states(statuses);
    fmt::print("status in {}; logs in {}\n", (args.options.out / "status.json").string(),
               (args.options.out / "logs").string());
    if (counts.failed > 0) {
        fmt::print(stderr,
                   "zopp: error: {} of {} sequences failed (zopp batch --resume reruns them)\n",
                   counts.failed, statuses.size());
        return kExitBadInput;
    }
    return kExitOk;
}

}  // namespace

CommandRunner add_batch_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand(
        "batch", "Run many sequences (convert + run), locally or on a Slurm cluster (resumable)");
    command->footer(
        "MANIFEST (YAML or JSON, docs/batch.md) lists the sequences:\n"
        "  format: zopp-batch/1\n"
        "  config: run.yaml                  # optional, zopp run --config for every sequence\n"
        "  set: [lift.parallax_filter=false] # optional, zopp run --set for every sequence\n"
        "  sequences:\n"
        "    - data/drive1                    # a sequence folder\n"
        "    - {name: seg-1, convert: {from: waymo, input: raw/segment-1.tfrecord}}\n"
        "    - {convert: {from: waymo, folder: raw/, suffix: .tfrecord}}  # one per file\n"
        "One job per sequence: convert (into OUT/sequences/NAME) when asked, then the stages of\n"
        "zopp run into OUT/runs/NAME, kept by the same fingerprints, so a rerun redoes only\n"
        "what is missing. OUT/status.json holds every sequence's state, stage, timings, peak\n"
        "memory and error line; OUT/logs/NAME.log its output.\n\n"
        "Executors:\n"
        "  local  --jobs N at once (default: cores / --threads), each with --threads; a job\n"
        "         starts only if the estimates of the running ones plus its own fit\n"
        "         --max-memory (default 80% of RAM). The estimate is --job-memory until a job\n"
        "         has finished, then 1.25 x a fit of peak memory against frames.\n"
        "  slurm  writes OUT/slurm/batch.sbatch, submits it as one job array (sbatch --array,\n"
        "         --cpus-per-task, --mem, --time, --partition, --gres, --account), and follows\n"
        "         it with squeue; tasks that vanish (scancel, preemption) are marked failed with\n"
        "         what sacct or scontrol says. OUT must be on a file system the nodes share.\n"
        "--resume runs only the sequences not done; --status prints the table and exits.\n"
        "Pooled metrics: zopp eval --gt-manifest MANIFEST --pred OUT.\n\n"
        "Examples:\n"
        "  zopp batch val.yaml --out runs/val --jobs 4 --threads 4 --max-memory 48G\n"
        "  zopp batch val.yaml --out /shared/val --executor slurm --cpus-per-task 8 --mem 6G \\\n"
        "      --time 1:00:00 --partition gpu --gres gpu:1");
    auto args = std::make_shared<BatchArguments>();
    batch::BatchOptions& o = args->options;
    command->add_option("MANIFEST", o.manifest, "the manifest (YAML or JSON)");
    command->add_option("--out", o.out, "the batch folder (created; an earlier batch is resumed)")
        ->required();
    command->add_option("--executor", o.executor, "local or slurm")
        ->check(CLI::IsMember({"local", "slurm"}));
    command->add_flag("--resume", o.resume, "run only the sequences not done (MANIFEST optional)");
    command->add_flag("--status", args->status, "print the per-sequence table and exit");
    command
        ->add_option("--threads", o.local.threads,
                     "threads per job (local; slurm: --cpus-per-task)")
        ->check(CLI::Range(1, 1024));
    command->add_option("--jobs", o.local.jobs, "local: jobs at once (0 = cores / --threads)")
        ->check(CLI::Range(0, 4096));
    command->add_option("--max-memory", args->max_memory, "local: memory for all jobs (e.g. 48G)");
    command->add_option("--job-memory", args->job_memory,
                        "local: a job's peak memory until one is measured (default 2G)");
    command->add_option("--cpus-per-task", o.slurm.cpus_per_task, "slurm: cores per job")
        ->check(CLI::Range(1, 4096));
    command->add_option("--mem", o.slurm.mem, "slurm: memory per job (default 4G)");
    command->add_option("--time", o.slurm.time, "slurm: time limit per job (default 1:00:00)");
    command->add_option("--partition", o.slurm.partition, "slurm: partition");
    command->add_option("--gres", o.slurm.gres, "slurm: generic resources, e.g. gpu:1");
    command->add_option("--account", o.slurm.account, "slurm: account to charge");
    command
        ->add_option("--poll", o.slurm.poll_s, "slurm: seconds between squeue calls (default 10)")
        ->check(CLI::Range(0.1, 3600.0));
    command->add_option("--job", args->job, "internal: run this one job of OUT here")
        ->group("");  // what the executors start; hidden from --help
    return [args] { return run_batch_command(*args); };
}

}  // namespace zopp::cli
