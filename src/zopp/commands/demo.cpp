// SPDX-License-Identifier: MIT
#include "zopp/commands/demo.hpp"

#include <chrono>

#include <fmt/core.h>

#include "zopp/commands/evaluate.hpp"
#include "zopp/commands/render_run.hpp"
#include "zopp/commands/synth_writer.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/config.hpp"
#include "zopp/pipeline/fingerprint.hpp"
#include "zopp/pipeline/runner.hpp"
#include "zopp/pipeline/stages.hpp"
#include "zopp/pipeline/synth_scenario.hpp"

namespace zopp::commands {

using pipeline::default_run_config;
using pipeline::load_scenario;
using pipeline::make_stages;
using pipeline::resolve_config;
using pipeline::run_pipeline;
using pipeline::RunOptions;
using pipeline::RunReport;
using pipeline::scenario_to_json;
using pipeline::Stage;
using pipeline::StageOutcome;
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// A finished synth folder (written whole by a rename) whose scenario, seed and length are the
// ones asked for; anything else in that place is refused rather than overwritten.
bool sequence_is_reusable(const fs::path& sequence,
                          const synth::Scenario& scenario,
                          std::uint64_t seed) {
    const fs::path stats = sequence / "gt" / "stats.json";
    if (!fs::exists(sequence / "sequence.json") || !fs::exists(stats)) return false;
    const io::Json document = io::load_json_file(stats, kSynthStatsFormat);
    return document.value("seed", std::uint64_t{0}) == seed && document.contains("scenario") &&
           document["scenario"] == scenario_to_json(scenario);
}

const nlohmann::json* find_path(const nlohmann::json& root,
                                std::initializer_list<const char*> path) {
    const nlohmann::json* node = &root;
    for (const char* key : path) {
        if (!node->is_object() || !node->contains(key)) return nullptr;
        node = &(*node)[key];
    }
    return node->is_number() ? node : nullptr;
}

// The scenario asked for, --frames applied.
synth::Scenario demo_scenario(const DemoOptions& options) {
    synth::Scenario scenario = load_scenario(options.scenario);
    if (options.frames) {
        scenario.frames = static_cast<int>(*options.frames);
        if (const std::string problem = synth::validate_scenario(scenario); !problem.empty()) {
            throw std::invalid_argument("--frames: " + problem);
        }
    }
    return scenario;
}

// The run's config before any work, so a bad --set fails at once. The occupancy grid is
// the scenario's truth grid (a scenario may choose another voxel size or extent), unless
// --set says otherwise.
nlohmann::json demo_config(const DemoOptions& options, const synth::Scenario& scenario) {
    const synth::OccupancyConfig& grid = scenario.occupancy;
    std::vector<std::string> overrides = {fmt::format("occupancy.voxel_m={}", grid.voxel_m),
                                          fmt::format("occupancy.min_x_m={}", grid.min_x_m),
                                          fmt::format("occupancy.min_y_m={}", grid.min_y_m),
                                          fmt::format("occupancy.min_z_m={}", grid.min_z_m),
                                          fmt::format("occupancy.max_x_m={}", grid.max_x_m),
                                          fmt::format("occupancy.max_y_m={}", grid.max_y_m),
                                          fmt::format("occupancy.max_z_m={}", grid.max_z_m)};
    overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
    return resolve_config(default_run_config(), std::nullopt, overrides);
}

// 1. The drive (kept when the folder already holds this scenario, seed and length).
DemoStep write_drive(const DemoOptions& options,
                     const synth::Scenario& scenario,
                     const fs::path& sequence,
                     const std::function<void(std::string_view)>& log) {
    const auto step_start = Clock::now();
    DemoStep step{"synth", 0.0, false};
    if (sequence_is_reusable(sequence, scenario, options.seed)) {
        step.reused = true;
        log(fmt::format("synth     kept {} ({} frames)", sequence.string(), scenario.frames));
    } else {
        if (fs::exists(sequence) && !fs::is_empty(sequence)) {
            throw io::InputError(sequence,
                                 "holds something other than this demo's drive (another "
                                 "scenario, seed or length): choose another --out");
        }
        SynthRequest request;
        request.out = sequence;
        request.scenario = scenario;
        request.seed = options.seed;
        request.show_progress = options.show_progress;
        request.cancel = options.cancel;
        const SynthSummary summary = write_synth_sequence(request);
        step.seconds = seconds_since(step_start);
        log(fmt::format("synth     {:8.2f} s  {} frames, {} tracks, {:.0f} LiDAR points/frame",
                        step.seconds, summary.frames, summary.tracks, summary.mean_points));
    }
    return step;
}

// 2. Every stage (resumes like zopp run).
DemoStep run_stages(const DemoOptions& options,
                    RunOptions run_options,
                    const DemoReport& report,
                    const std::function<void(std::string_view)>& log) {
    const auto step_start = Clock::now();
    const std::vector<std::unique_ptr<Stage>> stages = make_stages();
    std::vector<const Stage*> order;
    for (const auto& stage : stages)
        order.push_back(stage.get());
    run_options.sequence = report.sequence;
    run_options.out = report.run;
    run_options.show_progress = options.show_progress;
    bool all_reused = true;
    const RunReport run = run_pipeline(order, run_options, [&](const StageOutcome& outcome) {
        all_reused = all_reused && outcome.reused;
        log(outcome.reused ? fmt::format("{:<9} kept from the last run", outcome.name)
                           : fmt::format("{:<9} {:8.2f} s", outcome.name, outcome.seconds));
    });
    (void)run;
    return {"run", seconds_since(step_start), all_reused};
}

// 3. The metrics.
void evaluate_demo(const DemoOptions& options,
                   DemoReport& report,
                   const std::function<void(std::string_view)>& log) {
    const auto step_start = Clock::now();
    EvalOptions eval;
    eval.gt_sequence = report.sequence;
    eval.pred_run = report.run;
    // No task list: every task whose ground truth exists (the demo ran every stage, so
    // every prediction is there).
    eval.show_progress = options.show_progress;
    report.metrics = evaluate_run(eval);
    io::write_json_atomic(report.metrics_json, report.metrics);
    report.steps.push_back({"eval", seconds_since(step_start), false});
    log(fmt::format("eval      {:8.2f} s  {}", report.steps.back().seconds,
                    report.metrics_json.string()));
}

// 4. The pictures and the report.
void render_demo(const DemoOptions& options,
                 const synth::Scenario& scenario,
                 const fs::path& pictures,
                 DemoReport& report,
                 const std::function<void(std::string_view)>& log) {
    const auto step_start = Clock::now();
    RenderOptions render;
    render.sequence = report.sequence;
    render.run = report.run;
    render.out = pictures;
    render.show_progress = options.show_progress;
    const std::size_t n = static_cast<std::size_t>(scenario.frames);
    const std::size_t every = std::max<std::size_t>(1, options.render_every);
    for (std::size_t f = 0; f < n; f += every)
        render.frames.push_back(f);
    if (render.frames.back() != n - 1) render.frames.push_back(n - 1);
    const RenderReport pictures_report = render_run(render);
    report.index_html = pictures_report.index_html;
    report.steps.push_back({"render", seconds_since(step_start), false});
    log(fmt::format("render    {:8.2f} s  {} pictures", report.steps.back().seconds,
                    pictures_report.images));
}

}  // namespace

DemoReport run_demo(const DemoOptions& options, const std::function<void(std::string_view)>& log) {
    const auto start = Clock::now();
    DemoReport report;
    report.sequence = options.out / "sequence";
    report.run = options.out / "run";
    report.metrics_json = report.run / "metrics.json";
    const fs::path pictures = options.out / "report";
    const synth::Scenario scenario = demo_scenario(options);
    // The run's config before any work, so a bad --set fails at once.
    RunOptions run_options;
    run_options.config = demo_config(options, scenario);
    report.steps.push_back(write_drive(options, scenario, report.sequence, log));
    report.steps.push_back(run_stages(options, run_options, report, log));
    evaluate_demo(options, report, log);
    render_demo(options, scenario, pictures, report, log);
    report.seconds = seconds_since(start);
    return report;
}

std::string key_metrics_text(const nlohmann::json& metrics) {
    struct Line {
        const char* label;
        std::initializer_list<const char*> path;
    };
    const Line lines[] = {
        {"2D association: objects with one global id", {"assoc", "object_purity"}},
        {"3D segmentation mIoU", {"seg", "miou"}},
        {"vehicle AP, IoU 0.7, L1, camera FOV", {"det_camera", "vehicle", "iou", "l1", "ap"}},
        {"vehicle recall, IoU 0.7, L1, camera FOV",
         {"det_camera", "vehicle", "iou", "l1", "recall"}},
        {"vehicle recall, BEV 1 m, camera FOV",
         {"det_camera", "vehicle", "distance", "1", "recall"}},
        {"pedestrian AP, IoU 0.5, L1, camera FOV", {"det_camera", "pedestrian", "iou", "l1", "ap"}},
        {"cyclist AP, IoU 0.5, L1, camera FOV", {"det_camera", "cyclist", "iou", "l1", "ap"}},
        {"vehicle MOTA, camera FOV", {"track_camera", "vehicle", "mota"}},
        {"vehicle motion state accuracy", {"track_camera", "vehicle", "motion_accuracy"}},
        {"occupancy mIoU (camera mask)", {"occ", "miou"}},
        {"occupancy flow EPE (m/s)", {"occ", "flow_epe"}},
    };
    std::string text;
    for (const Line& line : lines) {
        if (const nlohmann::json* value = find_path(metrics, line.path)) {
            text += fmt::format("  {:<44} {:.3f}\n", line.label, value->get<double>());
        }
    }
    return text;
}

}  // namespace zopp::commands
