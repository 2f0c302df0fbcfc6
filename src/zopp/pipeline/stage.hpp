// SPDX-License-Identifier: MIT
// The stage interface. A stage's algorithm is a pure function in its own library
// (src/zopp/<stage>/, no I/O); its Stage adapter reads the inputs through zopp::io, calls it with
// its config struct, and writes the outputs into the run folder. The runner owns the order,
// the resume decision and the timings.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/io/sequence_io.hpp"

namespace zopp::pipeline {

/// What a stage sees while it runs.
struct StageContext {
    const io::SequenceReader& sequence;
    std::filesystem::path run_dir;
    const nlohmann::json& config;  ///< the whole resolved config; a stage reads its sections
    bool show_progress = false;    ///< draw a ProgressBar (stderr is a terminal)
    /// Counts the stage reports into run.json ("points_labeled": 1.2e6, "tracks": 42, ...).
    std::map<std::string, double> counts;
};

class Stage {
  public:
    virtual ~Stage() = default;

    /// The name used by --from/--until and in run.json ("vision", "lift", ...).
    [[nodiscard]] virtual std::string_view name() const = 0;
    /// The config sections whose values change this stage's outputs (part of its fingerprint).
    [[nodiscard]] virtual std::vector<std::string> config_sections() const = 0;
    /// The defaults of the sections this stage owns, {"lift": {...}}, made from its config
    /// struct (the paper's values are defined once, there). A stage may read sections another
    /// stage owns (list them in config_sections) but defines only its own.
    [[nodiscard]] virtual nlohmann::json default_config() const = 0;
    /// What the stage reads from outside the sequence and the run folder (imported masks, model
    /// files), as text that changes when those files do (sizes, mtimes): part of its
    /// fingerprint, so replaced inputs are never "kept from the last run". Default: nothing.
    [[nodiscard]] virtual std::string input_fingerprint(const nlohmann::json& config) const {
        (void)config;
        return {};
    }
    /// The files (relative to the run folder) that must exist for the stage to count as done.
    [[nodiscard]] virtual std::vector<std::filesystem::path> outputs(
        const core::SequenceInfo& info) const = 0;
    /// Does the work. Throws io::InputError on bad input; must write outputs atomically.
    virtual void run(StageContext& context) const = 0;
};

}  // namespace zopp::pipeline
