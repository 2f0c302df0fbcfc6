// SPDX-License-Identifier: MIT
// zopp eval: the paper's metrics of a run against a sequence's ground truth.
#include <set>
#include <sstream>

#include <fmt/core.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/batch/dataset_eval.hpp"
#include "zopp/commands/evaluate.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::cli {
namespace {

struct EvalArguments {
    std::filesystem::path gt;
    std::filesystem::path pred;
    std::string tasks;
    std::filesystem::path json;
    bool waymo_strict = false;
    std::filesystem::path gt_manifest;  ///< a batch manifest: pooled over its sequences
    std::size_t worst = 5;
};

std::set<std::string> split_tasks(const std::string& text) {
    std::set<std::string> tasks;
    std::stringstream stream(text);
    std::string task;
    while (std::getline(stream, task, ',')) {
        if (!task.empty()) tasks.insert(task);
    }
    return tasks;
}

// --gt-manifest: every sequence of a batch scored together (commands::evaluate_dataset).
int run_dataset_eval(const EvalArguments& args) {
    const batch::DatasetInputs inputs = batch::dataset_inputs(args.gt_manifest, args.pred);
    for (const std::string& line : inputs.excluded)
        fmt::print(stderr, "eval: left out {}\n", line);
    commands::EvalOptions options;
    options.tasks = split_tasks(args.tasks);
    options.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    options.waymo_strict = args.waymo_strict;
    nlohmann::json metrics = commands::evaluate_dataset(inputs.sequences, options);
    metrics["excluded"] = inputs.excluded;
    fmt::print("Pooled over {} sequences ({} frames){}\n", inputs.sequences.size(),
               metrics["frames"].dump(),
               inputs.excluded.empty() ? "" : fmt::format(", {} left out", inputs.excluded.size()));
    fmt::print("{}", commands::format_metrics_tables(metrics));
    fmt::print("{}", commands::format_sequence_tables(metrics, args.worst));
    if (!args.json.empty()) {
        io::write_json_atomic(args.json, metrics);
        fmt::print("metrics written to {}\n", args.json.string());
    }
    return kExitOk;
}

int run_eval(const EvalArguments& args) {
    if (!args.gt_manifest.empty()) {
        if (!args.gt.empty()) throw std::invalid_argument("give --gt or --gt-manifest, not both");
        return run_dataset_eval(args);
    }
    if (args.gt.empty()) throw std::invalid_argument("zopp eval needs --gt (or --gt-manifest)");
    commands::EvalOptions options;
    options.gt_sequence = args.gt;
    options.pred_run = args.pred;
    options.tasks = split_tasks(args.tasks);
    options.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    options.waymo_strict = args.waymo_strict;
    const nlohmann::json metrics = commands::evaluate_run(options);
    fmt::print("{}", commands::format_metrics_tables(metrics));
    if (!args.json.empty()) {
        io::write_json_atomic(args.json, metrics);
        fmt::print("metrics written to {}\n", args.json.string());
    }
    return kExitOk;
}

}  // namespace

CommandRunner add_eval_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("eval", "Score a run against a sequence's ground truth");
    command->footer(
        "Tasks (default: every task whose ground truth exists in SEQUENCE/gt):\n"
        "  det    3D detection per group (vehicle, pedestrian, cyclist, sign, ...).\n"
        "         iou: Waymo's definition: 3D IoU of upright boxes, Hungarian matching at\n"
        "         0.7 (vehicle) / 0.5 (others), 101 score cut-offs, AP and APH (heading-weighted,\n"
        "         1 - |dheading|/pi) with Waymo's interpolation, L1 (> 5 points) and L2 (all with\n"
        "         points), recall with all predictions; range: the same per 3D distance shard\n"
        "         0-30, 30-50, 50+ m. distance: nuScenes' definition: greedy by score, BEV centre\n"
        "         distance below 0.5, 1, 2, 4 m, calc_ap (101 recall points, min recall and\n"
        "         precision 0.1), recall, and their mean.\n"
        "  track  MOTA (Waymo matching, best score cut-off), MOTP (mean IoU of matches, 1 is\n"
        "         perfect), id switches, HOTA (on 3D IoU, mean over alpha 0.05..0.95).\n"
        "  seg    per-point IoU per class and mIoU (classes present); seg_camera: only points\n"
        "         that some camera sees (the paper's dagger setting).\n"
        "  occ    Occ3D mIoU over the camera mask (one confusion matrix over all frames, free\n"
        "         not averaged), per-class IoU, flow end-point error (m/s) on moving voxels.\n"
        "Definitions and references: docs/metrics.md. Every number goes to --json as\n"
        "zopp-metrics/1 (fractions in [0, 1], counts, errors in m/s).\n\n"
        "Example: zopp eval --gt data/drive --pred runs/drive --json runs/drive/metrics.json\n"
        "Dataset: zopp eval --gt-manifest val.yaml --pred runs/val (a zopp batch folder) pools\n"
        "every sequence's detections, points and voxels before each metric, as the official\n"
        "tools do, then prints the per-sequence table and the worst sequences.");
    auto args = std::make_shared<EvalArguments>();
    command->add_option("--gt", args->gt, "the sequence folder whose gt/ is the truth");
    command->add_option("--gt-manifest", args->gt_manifest,
                        "a zopp batch manifest: score all its sequences pooled, with --pred the\n"
                        "batch folder (docs/batch.md)");
    command->add_option("--worst", args->worst,
                        "with --gt-manifest: list this many worst sequences");
    command
        ->add_option("--pred", args->pred,
                     "the run folder to score (SEQUENCE/gt scores the truth itself)")
        ->required();
    command->add_option("--tasks", args->tasks,
                        "comma-separated subset of det,track,seg,occ,assoc");
    command->add_option("--json", args->json, "write every number here (zopp-metrics/1)");
    command->add_flag(
        "--waymo-strict", args->waymo_strict,
        "count predictions on ground truth without LiDAR points as false positives, as Waymo\n"
        "does (default: such ground truth is don't-care)");
    return [args] { return run_eval(*args); };
}

}  // namespace zopp::cli
