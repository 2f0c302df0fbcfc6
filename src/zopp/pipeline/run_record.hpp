// SPDX-License-Identifier: MIT
// run.json (docs/formats.md): the config used, versions, and per stage its status,
// fingerprint, timing and counts. Rewritten atomically after every stage, so a killed run leaves
// a record of exactly the stages that finished.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace zopp::pipeline {

inline constexpr std::string_view kRunFormat = "zopp-run/1";

struct StageRecord {
    std::string fingerprint;  ///< of the sequence, the stage's config sections and its inputs
    double seconds = 0.0;     ///< wall time of the stage's last real run
    std::map<std::string, double> counts;
    /// Per frame, the wall time of the stage's frame-parallel jobs (frame_timings.hpp); empty
    /// for a stage with none, or a run.json written before zopp recorded them.
    std::vector<double> frame_seconds{};
};

struct RunRecord {
    std::string zopp_version;
    std::string sequence_path;
    std::string sequence_name;
    std::string sequence_fingerprint;
    nlohmann::json config;
    int threads = 0;
    std::map<std::string, StageRecord> stages;  ///< finished stages only
};

/// The record in run_dir, if run.json exists. Throws io::InputError if it exists but is invalid.
[[nodiscard]] std::optional<RunRecord> read_run_record(const std::filesystem::path& run_dir);
void write_run_record(const std::filesystem::path& run_dir, const RunRecord& record);

/// Throws io::InputError naming run_dir/run.json if that run was made from another sequence
/// than the one at sequence (compared by fingerprint). A folder without run.json (a sequence's
/// gt/, outputs of another tool) passes.
void check_run_matches_sequence(const std::filesystem::path& run_dir, const std::filesystem::path& sequence);

}  // namespace zopp::pipeline
