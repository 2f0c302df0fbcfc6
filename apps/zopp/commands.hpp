// SPDX-License-Identifier: MIT
// Each subcommand registers itself on the app and returns the function that runs it.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace zopp::cli {

/// Runs a parsed subcommand; returns the process exit status.
using CommandRunner = std::function<int()>;

/// zopp info SEQUENCE: validate a sequence folder and summarise it.
CommandRunner add_info_command(CLI::App& app);

/// zopp synth --out DIR [--frames N] [--seed S] [--scenario NAME|FILE]: a synthetic sequence.
CommandRunner add_synth_command(CLI::App& app);

/// zopp run SEQUENCE --out RUN [--config FILE] [--set k=v] [--from S] [--until S]: the stages.
CommandRunner add_run_command(CLI::App& app);

/// zopp eval --gt SEQUENCE --pred RUN: the paper's metrics.
CommandRunner add_eval_command(CLI::App& app);

/// zopp render SEQUENCE [RUN] --out DIR: pictures and an HTML report.
CommandRunner add_render_command(CLI::App& app);

/// zopp demo [--out DIR]: synth -> run -> eval -> render on the embedded default.
CommandRunner add_demo_command(CLI::App& app);

/// zopp convert --from DATASET INPUT --out DIR: a dataset's files to a sequence folder.
CommandRunner add_convert_command(CLI::App& app);

/// zopp export RUN --to FORMAT --out DIR: a run's labels in other tools' formats.
CommandRunner add_export_command(CLI::App& app);
/// zopp batch MANIFEST --out DIR [--executor local|slurm] [--resume] [--status]: many sequences.
CommandRunner add_batch_command(CLI::App& app);
/// zopp models check FILE...: load model files, check their contracts, time a forward pass.
CommandRunner add_models_command(CLI::App& app);
/// zopp view SEQUENCE [RUN] --out FILE.html: an interactive 3D viewer in one HTML file.
CommandRunner add_view_command(CLI::App& app);

}  // namespace zopp::cli
