// SPDX-License-Identifier: MIT
// Runs the stages in order over a sequence into a run folder, resuming: a stage whose
// fingerprint (sequence + its config sections + the stages before it) matches run.json and
// whose outputs exist is reused, not redone.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

struct RunOptions {
    std::filesystem::path sequence;
    std::filesystem::path out;
    nlohmann::json config;  ///< resolved (resolve_config)
    /// Re-run this stage and the ones after it. The stages before it are not run: their valid
    /// outputs are kept, and files without a record (another tool's) are read as they are.
    std::optional<std::string> from;
    std::optional<std::string> until;  ///< stop after this stage
    int threads = 0;                   ///< recorded in run.json; main() sets the TBB limit
    bool show_progress = false;
    /// Check every sensor file of the sequence (io::precheck_sequence) before the first stage;
    /// false (--no-precheck) leaves each file to be checked when a stage reads it.
    bool precheck = true;
    /// Called once the precheck passed, with its time in seconds and the files it checked.
    std::function<void(double, std::size_t)> on_precheck;
};

struct StageOutcome {
    std::string name;
    bool reused = false;  ///< outputs of an earlier run were kept
    bool external =
        false;             ///< before --from, no valid record: not run, its files taken as they are
    double seconds = 0.0;  ///< this run's wall time (0 when reused)
    std::map<std::string, double> counts;
};

struct RunReport {
    std::vector<StageOutcome> stages;
    double seconds = 0.0;
    double precheck_seconds = 0.0;   ///< the time of the file check (0 with precheck off)
    std::size_t precheck_files = 0;  ///< LiDAR and image files it checked
};

/// Runs stages[0 .. until] (re-running from `from` on). on_stage is called after each stage.
/// Throws std::invalid_argument for an unknown --from/--until name (a usage error) and
/// io::InputError for bad input, including a run folder that belongs to another sequence.
[[nodiscard]] RunReport run_pipeline(std::span<const Stage* const> stages,
                                     const RunOptions& options,
                                     const std::function<void(const StageOutcome&)>& on_stage = {});

}  // namespace zopp::pipeline
