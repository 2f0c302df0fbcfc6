// SPDX-License-Identifier: MIT
// zopp view: an interactive 3D viewer of a run, as one self-contained HTML file.
#include <fmt/core.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/commands/render_run.hpp"
#include "zopp/commands/view_run.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::cli {
namespace {

struct ViewArguments {
    commands::ViewOptions options;
    std::filesystem::path run;
    std::string frames;
};

int run_view(ViewArguments& args) {
    commands::ViewOptions& options = args.options;
    if (!args.run.empty()) options.run = args.run;
    options.show_progress = pipeline::ProgressBar::stderr_is_terminal();
    if (!args.frames.empty()) {
        const core::SequenceInfo info = io::read_sequence_info(options.sequence);
        options.frames = commands::parse_frame_list(args.frames, info.frame_count);
    }
    const commands::ViewReport report = commands::view_run(options);
    fmt::print("{}: {} frames, {} run boxes, {} truth boxes, {:.1f} MB; open it in a browser\n",
               options.out.string(), report.frames, report.run_boxes, report.truth_boxes,
               static_cast<double>(report.bytes) / 1e6);
    return kExitOk;
}

}  // namespace

CommandRunner add_view_command(CLI::App& app) {
    CLI::App* command =
        app.add_subcommand("view", "Write an interactive 3D viewer of a run (one HTML file)");
    command->footer(
        "Writes one HTML file that opens offline in any browser with WebGL (no server, nothing\n"
        "fetched): LiDAR points coloured by class, instance, height or intensity; the run's\n"
        "boxes in class colour with track ids, the truth's boxes dashed beside them (when\n"
        "SEQUENCE/gt exists); the ego path; the camera images with the run's masks blended in\n"
        "and every box projected. A frame slider with play/pause (space, arrow keys), a class\n"
        "filter, and click-to-inspect: a box's size, score, motion state and track history.\n"
        "The file holds at most --max-points points per frame (evenly spaced over the sweep)\n"
        "and camera images scaled to --image-width; frames are decoded when first shown.\n"
        "three.js is inlined from Debian's libjs-three (--three-dir).\n\n"
        "Example: zopp view data/drive runs/drive --out runs/drive/view.html");
    auto args = std::make_shared<ViewArguments>();
    commands::ViewOptions& o = args->options;
    command->add_option("SEQUENCE", o.sequence, "the sequence folder")->required();
    command->add_option("RUN", args->run, "the run folder (optional: without it, the truth)");
    command->add_option("--out", o.out, "the HTML file to write")->required();
    command->add_option("--frames", args->frames,
                        "frames to include, e.g. 0,5,10-20 (default: all)");
    command
        ->add_option("--max-points", o.config.max_points_per_frame,
                     "LiDAR points kept per frame, evenly spaced (0 = all)")
        ->capture_default_str();
    command
        ->add_option("--image-width", o.config.image_width_px,
                     "camera images scaled down to this width in pixels (0 = no images)")
        ->capture_default_str()
        ->check(CLI::Range(0, 8192));
    command->add_option("--jpeg-quality", o.config.jpeg_quality, "of the embedded images (1-100)")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    command
        ->add_option("--three-dir", o.three_dir,
                     "the folder of three.min.js (Debian's libjs-three)")
        ->capture_default_str();
    return [args] { return run_view(*args); };
}

}  // namespace zopp::cli
