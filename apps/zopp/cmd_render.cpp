// SPDX-License-Identifier: MIT
// zopp render: pictures of a sequence's ground truth and a run's outputs, and an HTML report.
#include <fmt/core.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/commands/render_run.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::cli {
namespace {

struct RenderArguments {
    std::filesystem::path sequence;
    std::filesystem::path run;
    std::filesystem::path out;
    std::string frames;
};

int run_render(const RenderArguments& args) {
    commands::RenderOptions options;
    options.sequence = args.sequence;
    if (!args.run.empty()) options.run = args.run;
    options.out = args.out;
    options.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    if (!args.frames.empty()) {
        const core::SequenceInfo info = io::read_sequence_info(args.sequence);
        options.frames = commands::parse_frame_list(args.frames, info.frame_count);
    }
    const commands::RenderReport report = commands::render_run(options);
    fmt::print("{} pictures written; open {}\n", report.images, report.index_html.string());
    return kExitOk;
}

}  // namespace

CommandRunner add_render_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("render", "Draw a sequence's truth and a run's outputs");
    command->footer(
        "Writes, per frame, DIR/NNNNNN/<CAMERA>.png (the image with mask outlines in their id\n"
        "colour, LiDAR points by class (by depth where there are no labels) and projected 3D\n"
        "boxes with a heading bar; the truth's panel above the run's), DIR/NNNNNN/bev.png (a\n"
        "bird's-eye view: points by class, boxes with id and heading, 2 s track trails; truth and\n"
        "run side by side) and DIR/NNNNNN/occupancy.png (top-down occupancy: class of the highest\n"
        "voxel, camera-invisible columns dimmed, moving voxels white), then DIR/index.html, a\n"
        "static report with RUN/metrics.json's tables and run.json's stage timings.\n\n"
        "Example: zopp render data/drive runs/drive --out runs/drive/pictures --frames 0,10-12");
    auto args = std::make_shared<RenderArguments>();
    command->add_option("SEQUENCE", args->sequence, "the sequence folder")->required();
    command->add_option("RUN", args->run, "a run folder to draw beside the truth (optional)");
    command->add_option("--out", args->out, "the folder for the pictures and index.html")
        ->required();
    command->add_option("--frames", args->frames, "frames to draw, e.g. 0,5,10-20 (default: all)");
    return [args] { return run_render(*args); };
}

}  // namespace zopp::cli
