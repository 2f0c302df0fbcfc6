// SPDX-License-Identifier: MIT
// zopp demo: the whole product on the embedded default drive: synth -> run (every stage) -> eval
// -> render, in one folder that resumes like a run (a finished step is kept, not redone).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace zopp::commands {

struct DemoOptions {
    std::filesystem::path out = "zopp-demo";
    std::string scenario = "default";
    std::optional<std::size_t> frames;  ///< default: the scenario's (50)
    std::uint64_t seed = 1;
    std::vector<std::string> overrides;  ///< --set for the run's config
    std::size_t render_every = 10;       ///< pictures of every n-th frame (and the last)
    bool show_progress = false;
    const std::atomic<bool>* cancel = nullptr;  ///< stops synth early (signal handler)
};

struct DemoStep {
    std::string name;  ///< synth, run, eval, render
    double seconds = 0.0;
    bool reused = false;
};

struct DemoReport {
    std::filesystem::path sequence;
    std::filesystem::path run;
    std::filesystem::path metrics_json;
    std::filesystem::path index_html;
    nlohmann::json metrics;
    std::vector<DemoStep> steps;
    double seconds = 0.0;
};

/// Runs the demo into options.out (sequence/, run/, run/metrics.json, report/index.html).
/// log receives one line per step and per stage. Throws io::InputError for bad input (a --out
/// holding something else), std::invalid_argument for a bad --set.
[[nodiscard]] DemoReport run_demo(const DemoOptions& options,
                                  const std::function<void(std::string_view)>& log);

/// The handful of numbers a first-time user looks at, one per line ("vehicle AP (IoU 0.7, L1)
/// 0.912"); a task missing from metrics is left out.
[[nodiscard]] std::string key_metrics_text(const nlohmann::json& metrics);

}  // namespace zopp::commands
