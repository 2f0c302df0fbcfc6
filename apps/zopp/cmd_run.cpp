// SPDX-License-Identifier: MIT
// zopp run: the pipeline's stages over a sequence into a run folder, resuming where it stopped.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <tbb/global_control.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/pipeline/config.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/runner.hpp"
#include "zopp/pipeline/stages.hpp"

namespace zopp::cli {
namespace {

struct RunArguments {
    std::filesystem::path sequence;
    std::filesystem::path out;
    std::filesystem::path config;
    std::vector<std::string> overrides;
    std::string from;
    std::string until;
    bool print_config = false;
    bool no_precheck = false;
};

std::string stage_names(const std::vector<std::unique_ptr<pipeline::Stage>>& stages) {
    std::string names;
    for (const auto& stage : stages)
        names += (names.empty() ? "" : ", ") + std::string(stage->name());
    return names.empty() ? "(none yet)" : names;
}

std::string counts_text(const std::map<std::string, double>& counts) {
    std::string text;
    for (const auto& [key, value] : counts)
        text += fmt::format("{}{} {}", text.empty() ? "" : ", ", key, io::number_text(value));
    return text;
}

int run_run(const RunArguments& args) {
    const std::vector<std::unique_ptr<pipeline::Stage>> stages = pipeline::make_stages();
    std::optional<std::filesystem::path> config_file;
    if (!args.config.empty()) config_file = args.config;
    pipeline::RunOptions options;
    options.config =
        pipeline::resolve_config(pipeline::default_run_config(), config_file, args.overrides);
    if (args.print_config) {
        fmt::print("{}", io::dump_json(options.config));
        return kExitOk;
    }
    if (args.sequence.empty() || args.out.empty()) {
        throw std::invalid_argument("zopp run needs SEQUENCE and --out (see zopp run --help)");
    }
    if (stages.empty()) throw std::invalid_argument("this build of zopp has no stages");
    options.sequence = args.sequence;
    options.out = args.out;
    if (!args.from.empty()) options.from = args.from;
    if (!args.until.empty()) options.until = args.until;
    options.threads = static_cast<int>(
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    options.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    options.precheck = !args.no_precheck;

    std::vector<const pipeline::Stage*> order;
    for (const auto& stage : stages)
        order.push_back(stage.get());
    const pipeline::RunReport report =
        pipeline::run_pipeline(order, options, [](const pipeline::StageOutcome& outcome) {
            const std::string counts = counts_text(outcome.counts);
            if (outcome.external) {
                fmt::print(
                    stderr,
                    "{:<10} not run (--from): its files in the run folder are read as they are\n",
                    outcome.name);
            } else if (outcome.reused) {
                fmt::print(stderr, "{:<10} kept from the last run{}\n", outcome.name,
                           counts.empty() ? "" : " (" + counts + ")");
            } else {
                fmt::print(stderr, "{:<10} {:8.2f} s{}\n", outcome.name, outcome.seconds,
                           counts.empty() ? "" : "  " + counts);
            }
        });
    // The precheck's cost on the summary line (stdout): on stderr it would be a second line
    // beside an error that follows it.
    if (options.precheck) {
        fmt::print("precheck of {} files in {:.2f} s\n", report.precheck_files,
                   report.precheck_seconds);
    }
    fmt::print("{} stage(s) in {:.2f} s; outputs and run.json in {}\n", report.stages.size(),
               report.seconds, args.out.string());
    return kExitOk;
}

}  // namespace

CommandRunner add_run_command(CLI::App& app) {
    CLI::App* command =
        app.add_subcommand("run", "Run the perception stages over a sequence (resumable)");
    const std::vector<std::unique_ptr<pipeline::Stage>> stages = pipeline::make_stages();
    command->footer(
        "Stages, in order: " + stage_names(stages) +
        ".\n"
        "Every stage writes its outputs into --out (docs/formats.md: masks/, points/,\n"
        "boxes.json, occupancy/) and its timing and counts into run.json. Running again into the\n"
        "same folder keeps every stage whose inputs and settings are unchanged and redoes the\n"
        "rest, so a killed run resumes where it stopped. --from STAGE forces that stage and the\n"
        "ones after it without running the ones before: their files in --out are read as they\n"
        "are (another tool's outputs, e.g. your own points/ for --from boxes). --until STAGE\n"
        "stops after it.\n\n"
        "Settings: every stage has a config section with the paper's defaults; see them all with\n"
        "  zopp run --print-config\n"
        "then override in a YAML/JSON file (--config) or one by one (--set section.key=value;\n"
        "later wins). Unknown keys and wrong types are errors.\n\n"
        "Example: zopp run data/drive --out runs/drive --set lift.parallax_filter=false");
    auto args = std::make_shared<RunArguments>();
    command->add_option("SEQUENCE", args->sequence, "the sequence folder (zopp-sequence/1)");
    command->add_option("--out", args->out, "the run folder (created; an earlier run is resumed)");
    command->add_option("--config", args->config, "a YAML or JSON file of settings")
        ->check(CLI::ExistingFile);
    command->add_option("--set", args->overrides, "section.key=value, repeatable")
        ->allow_extra_args(false);
    command->add_option("--from", args->from, "re-run this stage and the ones after it");
    command->add_option("--until", args->until, "stop after this stage");
    command->add_flag("--no-precheck", args->no_precheck,
                      "skip the check of every LiDAR file's size and image header before the "
                      "first stage (each file is then checked when a stage reads it)");
    command->add_flag("--print-config", args->print_config,
                      "print the resolved settings (defaults + --config + --set) and exit");
    return [args] { return run_run(*args); };
}

}  // namespace zopp::cli
