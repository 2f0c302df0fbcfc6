// SPDX-License-Identifier: MIT
#include "zopp/pipeline/runner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/sequence_check.hpp"
#include "zopp/pipeline/fingerprint.hpp"
#include "zopp/pipeline/frame_timings.hpp"
#include "zopp/pipeline/run_record.hpp"
#include "zopp/version.hpp"

namespace zopp::pipeline {
namespace {

// Gives the memory a stage freed back to the system before the next stage starts. glibc keeps
// freed heap pages mapped (in every thread's arena), and the next stage's allocations of other
// sizes do not all reuse them: without this, a whole run's peak is above every stage's own
// (docs/batch.md "Memory per job"). Costs milliseconds once per stage; no output depends on it.
void return_freed_memory() {
#if defined(__GLIBC__)
    (void)malloc_trim(0);
#endif
}

// Rounded to 0.1 ms, and empty where the stage timed no frame (no frame-parallel part).
std::vector<double> frame_seconds_of(const FrameTimings& timings) {
    std::vector<double> seconds;
    bool any = false;
    for (const double s : timings.seconds()) {
        seconds.push_back(std::round(s * 1e4) / 1e4);
        any = any || s > 0.0;
    }
    return any ? seconds : std::vector<double>{};
}

std::size_t stage_index(std::span<const Stage* const> stages,
                        const std::string& name,
                        const char* flag) {
    std::string names;
    for (std::size_t i = 0; i < stages.size(); ++i) {
        if (stages[i]->name() == name) return i;
        names += (i ? ", " : "") + std::string(stages[i]->name());
    }
    throw std::invalid_argument(std::string(flag) + ": unknown stage '" + name +
                                "' (stages: " + names + ")");
}

// Each stage's fingerprint chains the previous one, so a change upstream invalidates all below.
std::vector<std::string> chain_fingerprints(std::span<const Stage* const> stages,
                                            const nlohmann::json& config,
                                            const std::string& sequence_fingerprint) {
    std::vector<std::string> fingerprints;
    std::string upstream = sequence_fingerprint;
    for (const Stage* stage : stages) {
        std::uint64_t hash = fnv1a64(upstream);
        hash = fnv1a64(stage->name(), hash);
        hash = fnv1a64(stage->input_fingerprint(config), hash);  // "" leaves the hash as it is
        for (const std::string& section : stage->config_sections()) {
            hash = fnv1a64(section, hash);
            hash = fnv1a64(config.contains(section) ? config[section].dump() : "null", hash);
        }
        upstream = hex64(hash);
        fingerprints.push_back(upstream);
    }
    return fingerprints;
}

bool outputs_exist(const Stage& stage,
                   const core::SequenceInfo& info,
                   const std::filesystem::path& run_dir) {
    for (const std::filesystem::path& output : stage.outputs(info)) {
        if (!std::filesystem::exists(run_dir / output)) return false;
    }
    return true;
}

// The stages --from forces (from first_forced on) and the last one --until lets run.
struct StageRange {
    std::size_t first_forced = 0;
    std::size_t last = 0;
};

StageRange stage_range(std::span<const Stage* const> stages, const RunOptions& options) {
    if (stages.empty()) throw std::invalid_argument("no stages to run");
    const std::size_t first_forced =
        options.from ? stage_index(stages, *options.from, "--from") : stages.size();
    const std::size_t last =
        options.until ? stage_index(stages, *options.until, "--until") : stages.size() - 1;
    if (options.from && first_forced > last) {
        throw std::invalid_argument("--from " + *options.from + " comes after --until " +
                                    *options.until);
    }
    return {first_forced, last};
}

// Before any stage, so that a bad file deep in the log costs a second, not the minutes
// of the stages before the one that reads it; and before run.json is touched.
void precheck(const io::SequenceReader& sequence, const RunOptions& options, RunReport& report) {
    const auto check_start = std::chrono::steady_clock::now();
    const io::PrecheckReport checked = io::precheck_sequence(sequence);
    report.precheck_files = checked.lidar_files + checked.image_files;
    report.precheck_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - check_start).count();
    if (options.on_precheck) options.on_precheck(report.precheck_seconds, report.precheck_files);
}

// The run's record: this run's settings, and the records (and so the outputs) of every stage
// of the previous run whose inputs are unchanged.
RunRecord start_record(const io::SequenceReader& sequence,
                       const RunOptions& options,
                       const std::string& sequence_fp,
                       const std::vector<std::string>& fingerprints,
                       const std::optional<RunRecord>& previous,
                       std::span<const Stage* const> stages) {
    RunRecord record;
    record.zopp_version = kVersion;
    record.sequence_path = std::filesystem::absolute(options.sequence).lexically_normal().string();
    record.sequence_name = sequence.info().name;
    record.sequence_fingerprint = sequence_fp;
    record.config = options.config;
    record.threads = options.threads;
    if (previous) {
        for (std::size_t i = 0; i < stages.size(); ++i) {
            const auto it = previous->stages.find(std::string(stages[i]->name()));
            if (it != previous->stages.end() && it->second.fingerprint == fingerprints[i]) {
                record.stages.insert(*it);
            }
        }
    }
    return record;
}

// Runs one stage, timed, its record written before (not done) and after (done).
void run_stage(const Stage& stage,
               const io::SequenceReader& sequence,
               const RunOptions& options,
               const std::string& fingerprint,
               RunRecord& record,
               StageOutcome& outcome) {
    const std::string& name = outcome.name;
    record.stages.erase(name);
    write_run_record(options.out, record);  // the stage is not done until it says so
    StageContext context{sequence, options.out, options.config, options.show_progress, {}};
    FrameTimings frame_timings(sequence.frame_count());
    const auto start = std::chrono::steady_clock::now();
    {
        const ScopedFrameTimings timing_scope(frame_timings);
        // The stage's files are made durable together, before the record calls them done.
        const io::DeferredSync sync(options.out);
        stage.run(context);
        sync.flush();
    }
    return_freed_memory();
    outcome.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcome.counts = context.counts;
    record.stages[name] = {fingerprint, outcome.seconds, outcome.counts,
                           frame_seconds_of(frame_timings)};
    write_run_record(options.out, record);
}

}  // namespace

RunReport run_pipeline(std::span<const Stage* const> stages,
                       const RunOptions& options,
                       const std::function<void(const StageOutcome&)>& on_stage) {
    const auto run_start = std::chrono::steady_clock::now();
    const StageRange range = stage_range(stages, options);
    const io::SequenceReader sequence(options.sequence);
    RunReport report;
    if (options.precheck) precheck(sequence, options, report);
    const std::string sequence_fp = sequence_fingerprint(options.sequence);
    const std::optional<RunRecord> previous = read_run_record(options.out);
    if (previous && previous->sequence_fingerprint != sequence_fp) {
        throw io::InputError(options.out / "run.json",
                             "this run folder belongs to another sequence ('" +
                                 previous->sequence_name + "' at " + previous->sequence_path +
                                 "): choose a new --out");
    }
    const std::vector<std::string> fingerprints =
        chain_fingerprints(stages, options.config, sequence_fp);
    RunRecord record = start_record(sequence, options, sequence_fp, fingerprints, previous, stages);
    for (std::size_t i = 0; i <= range.last; ++i) {
        const Stage& stage = *stages[i];
        const std::string name(stage.name());
        StageOutcome outcome;
        outcome.name = name;
        const auto done = record.stages.find(name);
        const bool reusable =
            done != record.stages.end() && outputs_exist(stage, sequence.info(), options.out);
        if (i < range.first_forced && reusable) {
            outcome.reused = true;
            outcome.counts = done->second.counts;
        } else if (i < range.first_forced && options.from) {
            // A stage before --from is never run: whatever of its outputs the folder holds
            // (written by another tool, or copied in) is what the stages after it read
            // (docs/architecture.md: any stage can be fed by a file another tool produced).
            // A missing input is then the reading stage's clear error.
            outcome.external = true;
        } else {
            run_stage(stage, sequence, options, fingerprints[i], record, outcome);
        }
        if (on_stage) on_stage(outcome);
        report.stages.push_back(std::move(outcome));
    }
    write_run_record(options.out, record);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
    return report;
}

}  // namespace zopp::pipeline
