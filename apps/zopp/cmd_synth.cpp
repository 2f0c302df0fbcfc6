// SPDX-License-Identifier: MIT
// zopp synth: writes a synthetic driving sequence with complete ground truth.
#include <atomic>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>
#ifdef __GLIBC__
#endif

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/commands/synth_writer.hpp"
#include "zopp/io/error.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/synth_scenario.hpp"

namespace zopp::cli {
namespace {

constexpr int kExitInterrupted = 130;

// Set by SIGINT/SIGTERM: the writer stops between frames and removes its temporary folder.
std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int /*signal*/) {
    g_cancel.store(true);
}

struct SynthOptions {
    std::filesystem::path out;
    std::optional<long long> frames;
    std::uint64_t seed = 1;
    std::string scenario = "default";
};

int run_synth(const SynthOptions& options) {
    synth::Scenario scenario = pipeline::load_scenario(options.scenario);
    if (options.frames) {
        if (*options.frames < 1 || *options.frames > 100000) {
            throw io::InputError("--frames",
                                 "must lie in 1..100000, got " + std::to_string(*options.frames));
        }
        scenario.frames = static_cast<int>(*options.frames);
        if (std::string problem = synth::validate_scenario(scenario); !problem.empty()) {
            if (problem.rfind("frames: ", 0) == 0) problem.erase(0, 8);
            throw io::InputError("--frames", problem);
        }
    }
    commands::SynthRequest request;
    request.out = options.out;
    request.scenario = scenario;
    request.seed = options.seed;
    request.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    request.cancel = &g_cancel;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    commands::SynthSummary summary;
    try {
        summary = commands::write_synth_sequence(request);
    } catch (const commands::SynthCancelled& cancelled) {
        std::fprintf(stderr, "zopp: %s\n", cancelled.what());
        return kExitInterrupted;
    }
    fmt::print("synth     scenario {}, seed {}, {} frames at {:.3g} Hz\n", scenario.name,
               options.seed, summary.frames, scenario.frame_rate_hz);
    fmt::print("lidar     {:.0f} points per frame on average (min {})\n", summary.mean_points,
               summary.min_points);
    fmt::print(
        "parallax  {:.0f} LiDAR points per frame hidden from a camera inside another "
        "object's mask (min {}, {} of {} frames)\n",
        summary.mean_parallax_points, summary.min_parallax_points, summary.frames_with_parallax,
        summary.frames);
    fmt::print("truth     {} tracks; gt/stats.json has the per-frame counts\n", summary.tracks);
    fmt::print("wrote     {} in {:.1f} s\n", options.out.string(), summary.seconds);
    return kExitOk;
}

}  // namespace

CommandRunner add_synth_command(CLI::App& app) {
    CLI::App* command =
        app.add_subcommand("synth", "Generate a synthetic driving sequence with full ground truth");
    command->footer(
        "Builds a procedural street (lanes, curbs, sidewalks, buildings, trees, poles, traffic\n"
        "lights, signs, cones), fills it with parked and moving vehicles, pedestrians, cyclists\n"
        "and motorcyclists that turn, stop and start, drives an ego vehicle through it at 10 Hz\n"
        "and renders a 64-beam roof LiDAR (2.1 m, above the cameras, so parallax occlusion is\n"
        "real) and five cameras. Writes a zopp-sequence/1 folder with gt/: boxes.json (tracks,\n"
        "num_points, difficulty), points/ (per-point class and instance), masks/ (per camera\n"
        "instance and semantic PNGs, tracks.json), occupancy/ (Occ3D grids with visibility masks\n"
        "and flow) and stats.json (points per frame, parallax-occluded points per camera).\n\n"
        "The same scenario and seed give the same bytes, whatever --threads. The folder appears\n"
        "whole or not at all (it is written as OUT.tmp-PID and renamed at the end); an existing\n"
        "non-empty OUT is refused.\n\n"
        "Scenarios: default (a few dozen objects of every class), dense (heavy traffic and\n"
        "occlusion), sparse-far (small, distant objects), or a YAML/JSON file laid over the\n"
        "defaults; every key and its meaning: scenarios/default.yaml and docs/synth.md.\n\n"
        "Examples:\n"
        "  zopp synth --out data/drive\n"
        "  zopp synth --out data/busy --scenario dense --frames 100 --seed 7\n"
        "  zopp synth --out data/mine --scenario my_street.yaml");
    auto options = std::make_shared<SynthOptions>();
    command->add_option("--out", options->out, "the sequence folder to create")->required();
    command->add_option("--frames", options->frames,
                        "number of frames (default: the scenario's, 50 for the built-ins)");
    command->add_option("--seed", options->seed, "random seed of the world (default 1)");
    command->add_option("--scenario", options->scenario,
                        "default, dense, sparse-far, or a .yaml/.json file (default: default)");
    return [options] { return run_synth(*options); };
}

}  // namespace zopp::cli
