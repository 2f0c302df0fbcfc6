// SPDX-License-Identifier: MIT
// zopp export: a run's labels in the formats other tools read (docs/exports.md).
#include <algorithm>
#include <chrono>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/export/export.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/run_record.hpp"

namespace zopp::cli {
namespace {

struct ExportArguments {
    std::filesystem::path run;
    std::filesystem::path sequence;
    std::string to;
    std::filesystem::path out;
    io::exports::ExportOptions options;
};

// The sequence: --sequence if given (checked against run.json's fingerprint), else the path
// run.json recorded (absolute: zopp run records it so).
std::filesystem::path resolve_sequence(const ExportArguments& args) {
    if (!args.sequence.empty()) {
        pipeline::check_run_matches_sequence(args.run, args.sequence);
        return args.sequence;
    }
    const std::optional<pipeline::RunRecord> record = pipeline::read_run_record(args.run);
    if (!record) {
        throw io::InputError(args.run / "run.json",
                             "file not found: give the sequence with --sequence SEQ");
    }
    if (!std::filesystem::exists(record->sequence_path)) {
        throw io::InputError(args.run / "run.json",
                             "the recorded sequence " + record->sequence_path +
                                 " does not exist: give it with --sequence SEQ");
    }
    return record->sequence_path;
}

std::vector<std::string> split_formats(const std::string& text) {
    std::vector<std::string> names;
    std::stringstream stream(text);
    std::string name;
    while (std::getline(stream, name, ','))
        if (!name.empty()) names.push_back(name);
    return names;
}

int run_export(const ExportArguments& args) {
    const auto start = std::chrono::steady_clock::now();
    const io::exports::ExportRun run =
        io::exports::load_export_run(args.run, resolve_sequence(args));
    pipeline::ProgressBar bar("export", 1000);
    io::exports::export_run(
        run, split_formats(args.to), args.options, args.out, [&bar](double fraction) {
            const auto target = static_cast<std::size_t>(std::clamp(fraction, 0.0, 1.0) * 1000.0);
            if (target > bar.done()) bar.advance(target - bar.done());
        });
    bar.finish();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print("export    {} ({} frames) -> {} in {:.1f} s\n", args.to, run.info.frame_count,
               args.out.string(), seconds);
    return kExitOk;
}

std::string format_list() {
    std::string text;
    for (const io::exports::ExportFormat& format : io::exports::export_formats())
        text += fmt::format("  {:15}{}\n", format.name, format.summary);
    return text;
}

}  // namespace

CommandRunner add_export_command(CLI::App& app) {
    CLI::App* command =
        app.add_subcommand("export", "Write a run's labels in the formats other tools read");
    command->footer(
        "Reads RUN/boxes.json (and RUN/points/ for the per-point formats) with the sequence's\n"
        "calibration, poses and LiDAR frames, and writes DIR in each format's own layout. Every\n"
        "format's frame, box origin, size order and yaw convention: docs/exports.md.\n\n"
        "Formats (--to takes one, a comma list, or all; several go to DIR/<format>/):\n" +
        format_list() +
        "\nThe sequence is the one run.json records, or --sequence (checked against run.json).\n"
        "DIR must not exist or be empty; it is written as a temporary sibling renamed at the\n"
        "end, so a failed export leaves nothing.\n\n"
        "Example: zopp export demo/run --to kitti-tracking --out exports/kitti");
    auto args = std::make_shared<ExportArguments>();
    command->add_option("RUN", args->run, "the run folder (boxes.json, points/, run.json)")
        ->required()
        ->check(CLI::ExistingDirectory);
    command->add_option("--to", args->to, "format(s): a name, a comma list, or all")
        ->required()
        ->check([](const std::string& text) {
            const std::vector<std::string> names = io::exports::export_format_names();
            for (const std::string& name : split_formats(text)) {
                if (std::find(names.begin(), names.end(), name) == names.end()) {
                    return "unknown format '" + name + "' (see zopp export --help)";
                }
            }
            return std::string();
        });
    command->add_option("--out", args->out, "the folder to write")->required();
    command->add_option("--sequence", args->sequence,
                        "the sequence folder (default: the one run.json records)");
    command->add_option("--camera", args->options.camera,
                        "KITTI's camera 2 (default: the sequence's first camera)");
    command
        ->add_option("--mcap-max-points", args->options.mcap_max_points,
                     "LiDAR points per frame in MCAP, every k-th kept (0 = all)")
        ->capture_default_str();
    return [args] { return run_export(*args); };
}

}  // namespace zopp::cli
