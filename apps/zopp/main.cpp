// SPDX-License-Identifier: MIT
// zopp: offboard, zero-shot panoptic perception for driving logs (ZOPP, NeurIPS 2024).
#include <cstdio>
#include <malloc.h>
#include <map>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/version.hpp"

int main(int argc, char** argv) {
    // zopp streams frames of many megabytes (inflated grids, label arrays, images). glibc serves
    // such blocks with mmap and returns them on free, so every frame page-faults its memory
    // afresh: half the time of `zopp eval --tasks occ` on this VM (0.61 s -> 0.33 s on 5
    // frames) and a fifth of zopp synth's CPU time, measured. Keeping freed memory in the heap
    // for reuse is a process-wide choice, so main makes it, not a library.
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
    CLI::App app{
        "zopp: offboard zero-shot panoptic perception for driving logs.\n"
        "Turns a logged drive (LiDAR, cameras, calibration, poses) and text prompts into 2D "
        "masks,\n"
        "per-point 3D labels, tracked 3D boxes and 4D occupancy, with no human labels\n"
        "(after the ZOPP paper, NeurIPS 2024).\n\n"
        "Exit status: 0 success, 1 bad input (one line on stderr names the file), 2 usage error.\n"
        "Run 'zopp COMMAND --help' for the options of a command.",
        "zopp"};
    app.set_version_flag("--version", std::string("zopp ") + zopp::kVersion);
    app.require_subcommand(1);
    app.fallthrough(true);  // global options may follow the subcommand: zopp info X --threads 2
    int threads = 0;
    app.add_option("--threads", threads,
                   "worker threads (0 = one per core); outputs do not depend on it")
        ->check(CLI::Range(0, 1024));

    std::map<const CLI::App*, zopp::cli::CommandRunner> runners;
    auto add = [&](zopp::cli::CommandRunner runner) {
        runners[app.get_subcommands({}).back()] = std::move(runner);
    };
    add(zopp::cli::add_info_command(app));
    add(zopp::cli::add_synth_command(app));
    add(zopp::cli::add_convert_command(app));
    add(zopp::cli::add_run_command(app));
    add(zopp::cli::add_eval_command(app));
    add(zopp::cli::add_render_command(app));
    add(zopp::cli::add_demo_command(app));
    add(zopp::cli::add_export_command(app));
    add(zopp::cli::add_batch_command(app));
    add(zopp::cli::add_models_command(app));
    add(zopp::cli::add_view_command(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForAllHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForVersion& version) {
        return app.exit(version);
    } catch (const CLI::ParseError& error) {
        app.exit(error);  // prints the message and the usage hint
        return zopp::cli::kExitUsage;
    }
    // The application owns the thread count; libraries never set it.
    std::optional<tbb::global_control> thread_limit;
    if (threads > 0) {
        thread_limit.emplace(tbb::global_control::max_allowed_parallelism,
                             static_cast<std::size_t>(threads));
    }
    for (const CLI::App* subcommand : app.get_subcommands()) {
        return zopp::cli::run_guarded(runners.at(subcommand));
    }
    return zopp::cli::kExitUsage;
}
