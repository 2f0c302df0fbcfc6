// SPDX-License-Identifier: MIT
// zopp demo: synth -> run -> eval -> render on the embedded default drive, then the key numbers.
#include <atomic>
#include <csignal>
#include <memory>

#include <fmt/core.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/commands/demo.hpp"
#include "zopp/commands/synth_writer.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::cli {
namespace {

std::atomic<bool> g_demo_cancel{false};
extern "C" void on_demo_signal(int /*signal*/) {
    g_demo_cancel.store(true);
}

struct DemoArguments {
    commands::DemoOptions options;
    std::size_t frames = 0;
};

int run_demo_command(DemoArguments& args) {
    commands::DemoOptions options = args.options;
    if (args.frames > 0) options.frames = args.frames;
    options.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    options.cancel = &g_demo_cancel;
    std::signal(SIGINT, on_demo_signal);
    std::signal(SIGTERM, on_demo_signal);
    fmt::print(stderr, "zopp demo: a synthetic drive through every stage, into {}/\n",
               options.out.string());
    commands::DemoReport report;
    try {
        report = commands::run_demo(
            options, [](std::string_view line) { fmt::print(stderr, "{}\n", line); });
    } catch (const commands::SynthCancelled& cancelled) {
        fmt::print(stderr, "zopp: {}\n", cancelled.what());
        return kExitBadInput;
    }
    fmt::print("\nzopp demo finished in {:.1f} s. Key metrics (full tables: {}):\n", report.seconds,
               report.metrics_json.string());
    fmt::print("{}", commands::key_metrics_text(report.metrics));
    fmt::print("\nReport with pictures: {}\n", report.index_html.string());
    fmt::print("Sequence: {}   Run: {}   (rerun: zopp run {} --out {})\n", report.sequence.string(),
               report.run.string(), report.sequence.string(), report.run.string());
    return kExitOk;
}

}  // namespace

CommandRunner add_demo_command(CLI::App& app) {
    CLI::App* command =
        app.add_subcommand("demo", "Synth, run, eval and render the embedded default drive");
    command->footer(
        "One command to see what zopp does. Into --out (default ./zopp-demo) it writes\n"
        "  sequence/   a synthetic drive with full ground truth (zopp synth, scenario default,\n"
        "              50 frames at 10 Hz, a roof LiDAR and five cameras),\n"
        "  run/        every stage's outputs and run.json (zopp run, the paper's defaults),\n"
        "  run/metrics.json   the scores against the ground truth (zopp eval),\n"
        "  report/index.html  pictures of every 10th frame and the tables (zopp render),\n"
        "then prints the key metrics. Running it again keeps what is finished (a killed demo\n"
        "resumes); --set changes a stage's setting and redoes that stage and the ones after it.\n\n"
        "Example: zopp demo --out /tmp/demo --set lift.parallax_filter=false");
    auto args = std::make_shared<DemoArguments>();
    command->add_option("--out", args->options.out, "the demo folder (default ./zopp-demo)");
    command->add_option("--frames", args->frames, "frames to synthesise (default 50)")
        ->check(CLI::Range(2, 100000));
    command->add_option("--seed", args->options.seed, "the synthetic world's seed (default 1)");
    command->add_option("--scenario", args->options.scenario,
                        "a built-in scenario (default, dense, sparse-far) or a YAML file");
    command->add_option("--set", args->options.overrides, "section.key=value for the run");
    return [args] { return run_demo_command(*args); };
}

}  // namespace zopp::cli
