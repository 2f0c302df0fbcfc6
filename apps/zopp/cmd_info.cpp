// SPDX-License-Identifier: MIT
// zopp info: validates every file of a sequence folder and prints what it holds.
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::cli {
namespace {

struct FrameCheck {
    std::size_t num_points = 0;
    std::optional<io::InputError> error;  ///< set if the frame is bad
};

// Reads and validates every LiDAR file and image of a frame.
FrameCheck check_frame(const io::SequenceReader& sequence, std::size_t frame) {
    FrameCheck check;
    try {
        for (std::size_t l = 0; l < sequence.info().lidars.size(); ++l) {
            check.num_points += sequence.read_lidar(frame, l).size();
        }
        for (std::size_t c = 0; c < sequence.info().cameras.size(); ++c) {
            (void)sequence.read_image(frame, c);
        }
    } catch (const io::InputError& error) {
        check.error = error;
    }
    return check;
}

double path_length_m(const std::vector<core::FramePose>& poses) {
    double length = 0.0;
    for (std::size_t i = 1; i < poses.size(); ++i) {
        length +=
            (poses[i].T_world_vehicle.translation() - poses[i - 1].T_world_vehicle.translation())
                .norm();
    }
    return length;
}

int run_info(const std::filesystem::path& path) {
    const io::SequenceReader sequence(path);
    const core::SequenceInfo& info = sequence.info();

    // Frames are checked in parallel; the first bad frame by index is reported, whatever the
    // thread count or timing, so the message is reproducible.
    std::vector<FrameCheck> checks(info.frame_count);
    {
        pipeline::ProgressBar progress("checking", info.frame_count);
        tbb::parallel_for(std::size_t{0}, info.frame_count, [&](std::size_t frame) {
            checks[frame] = check_frame(sequence, frame);
            progress.advance();
        });
    }
    std::size_t total_points = 0;
    for (const FrameCheck& check : checks) {
        if (check.error) throw *check.error;
        total_points += check.num_points;
    }

    const double duration_s =
        sequence.poses().back().timestamp_s - sequence.poses().front().timestamp_s;
    fmt::print("sequence  {} ({})\n", info.name, path.string());
    fmt::print("frames    {} at {:.3g} Hz, {:.1f} s, {:.1f} m driven\n", info.frame_count,
               info.frame_rate_hz, duration_s, path_length_m(sequence.poses()));
    fmt::print("lidar     {} sensor(s), {:.0f} points per frame on average\n", info.lidars.size(),
               static_cast<double>(total_points) / static_cast<double>(info.frame_count));
    for (const core::LidarSensor& lidar : info.lidars) {
        const Eigen::Vector3d& t = lidar.T_vehicle_lidar.translation();
        fmt::print("  {:<14} at ({:.2f}, {:.2f}, {:.2f}) m\n", lidar.name, t.x(), t.y(), t.z());
    }
    fmt::print("cameras   {}\n", info.cameras.size());
    for (const core::CameraSensor& camera : info.cameras) {
        const core::Intrinsics& k = camera.model.intrinsics();
        const bool distorted = camera.model.distortion().model != core::DistortionModel::kNone;
        fmt::print("  {:<14} {}x{} px, fx {:.1f} px, {}\n", camera.name, camera.model.width_px(),
                   camera.model.height_px(), k.fx,
                   distorted ? "radial-tangential" : "no distortion");
    }
    const std::filesystem::path gt = path / "gt";
    if (std::filesystem::is_directory(gt)) {
        std::string parts;
        if (std::filesystem::exists(gt / "boxes.json")) {
            const auto tracks = io::read_boxes(gt / "boxes.json", info.frame_count);
            parts += fmt::format(" boxes ({} tracks)", tracks.size());
        }
        for (const char* folder : {"points", "masks", "occupancy"}) {
            if (std::filesystem::is_directory(gt / folder)) parts += std::string(" ") + folder;
        }
        fmt::print("truth    {}\n", parts.empty() ? " (gt/ is empty)" : parts);
    } else {
        fmt::print("truth     none (no gt/ folder)\n");
    }
    fmt::print("ok: every file of the sequence is valid\n");
    return kExitOk;
}

}  // namespace

CommandRunner add_info_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("info", "Validate a sequence folder and summarise it");
    command->footer(
        "Reads sequence.json and poses.json, then every LiDAR file and camera image, and checks\n"
        "them against the calibration (record sizes, finite points, image sizes, rigid poses).\n"
        "Prints the sensors, the drive and the ground truth present; on the first bad file,\n"
        "prints one line naming it and exits with status 1.\n\n"
        "Example: zopp info data/my_drive");
    auto path = std::make_shared<std::filesystem::path>();
    command->add_option("SEQUENCE", *path, "the sequence folder (holds sequence.json)")->required();
    return [path] { return run_info(*path); };
}

}  // namespace zopp::cli
