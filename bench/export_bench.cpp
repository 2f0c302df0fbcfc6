// SPDX-License-Identifier: MIT
// zopp export (issue 19): every format of a run at once (--to all), end to end: boxes, per-point
// labels and LiDAR points read, every file written. BM_ExportAll/N builds an N-frame sequence
// of the synthetic drive's size (145,863 points per frame, 80 tracks) in a temporary folder;
// with ZOPP_EXPORT_BENCH_SEQUENCE=SEQ set, BM_ExportSequence exports SEQ's gt/ (a run-folder
// layout: boxes.json, points/) instead, e.g. a 200-frame `zopp synth` drive.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include <benchmark/benchmark.h>

#include "zopp/io/boxes_io.hpp"
#include "zopp/io/export/export.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

namespace fs = std::filesystem;
using namespace zopp;

constexpr std::size_t kPoints = 145863;
constexpr std::uint32_t kTracks = 80;

// A drive along +x with one LiDAR and one camera; points on a deterministic spiral; tracks
// moving beside the road; every point labelled.
void make_sequence(const fs::path& dir, std::size_t frames) {
    core::SequenceInfo info;
    info.name = "bench_drive";
    info.frame_count = frames;
    info.lidars.push_back({"TOP", core::SE3::from_yaw(0.0, {0.0, 0.0, 1.8})});
    Eigen::Matrix3d R_vehicle_camera;  // OpenCV axes: x right, y down, z forward
    R_vehicle_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    info.cameras.push_back({"FRONT", core::PinholeCamera(320, 200, {200.0, 200.0, 160.0, 100.0}),
                            core::SE3(R_vehicle_camera, Eigen::Vector3d(1.5, 0.0, 1.6))});
    std::vector<core::FramePose> poses;
    std::vector<core::Track> tracks(kTracks);
    for (std::uint32_t t = 0; t < kTracks; ++t) {
        tracks[t].id = t + 1;
        tracks[t].class_id = t % 3 == 0 ? core::ClassId::kPedestrian : core::ClassId::kCar;
        tracks[t].motion = t % 2 == 0 ? core::MotionState::kDynamic : core::MotionState::kStatic;
    }
    for (std::size_t f = 0; f < frames; ++f) {
        const double time = 0.1 * static_cast<double>(f);
        poses.push_back({f, time, core::SE3::from_yaw(0.0, {5.0 * time, 0.0, 0.0})});
        core::PointCloud cloud;
        cloud.points.resize(kPoints);
        std::vector<core::PointLabel> labels(kPoints);
        for (std::size_t i = 0; i < kPoints; ++i) {
            const double a = 0.001 * static_cast<double>(i),
                         r = 3.0 + std::fmod(0.37 * static_cast<double>(i), 60.0);
            cloud.points[i] = {
                static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                static_cast<float>(std::fmod(0.01 * static_cast<double>(i), 3.0) - 1.0), 0.5F};
            labels[i] = {static_cast<std::uint16_t>(i % core::kNumClasses), 0,
                         static_cast<std::uint32_t>(i % (kTracks + 1))};
        }
        io::write_lidar_file(io::lidar_file(dir, f, "TOP"), cloud);
        io::write_point_labels(dir / "gt" / "points" / (io::frame_stem(f) + ".bin"), labels);
        for (std::uint32_t t = 0; t < kTracks; ++t) {
            core::TrackBox box;
            box.frame = f;
            box.box.center = {10.0 + 2.0 * t - 5.0 * time + (t % 2 == 0 ? 8.0 * time : 0.0),
                              t % 4 < 2 ? 4.0 : -4.0, 0.8};
            box.box.size = {4.5, 1.9, 1.6};
            box.box.heading_rad = 0.1 * t;
            box.score = 0.9;
            tracks[t].boxes.push_back(box);
        }
    }
    io::write_sequence_info(dir, info);
    io::write_poses(dir, poses);
    io::write_boxes(dir / "gt" / "boxes.json", tracks);
}

// ZOPP_EXPORT_BENCH_FORMATS=kitti,mcap narrows the export to those formats (default: all).
void export_all(benchmark::State& state, const fs::path& sequence, const fs::path& scratch) {
    const io::exports::ExportRun run = io::exports::load_export_run(sequence / "gt", sequence);
    const char* formats = std::getenv("ZOPP_EXPORT_BENCH_FORMATS");
    std::vector<std::string> names;
    std::string list = formats != nullptr ? formats : "all";
    for (std::size_t start = 0; start <= list.size();) {
        const std::size_t end = std::min(list.find(',', start), list.size());
        if (end > start) names.push_back(list.substr(start, end - start));
        start = end + 1;
    }
    for (auto _ : state) {
        state.PauseTiming();
        fs::remove_all(scratch / "out");
        state.ResumeTiming();
        io::exports::export_run(run, names, {}, scratch / "out");
    }
    state.counters["frames"] = static_cast<double>(run.info.frame_count);
    fs::remove_all(scratch / "out");
}

void BM_ExportAll(benchmark::State& state) {
    const fs::path dir =
        fs::temp_directory_path() / ("zopp-export-bench-" + std::to_string(::getpid()));
    make_sequence(dir / "seq", static_cast<std::size_t>(state.range(0)));
    export_all(state, dir / "seq", dir);
    fs::remove_all(dir);
}
BENCHMARK(BM_ExportAll)->Arg(2)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ExportSequence(benchmark::State& state) {
    const char* sequence = std::getenv("ZOPP_EXPORT_BENCH_SEQUENCE");
    if (sequence == nullptr) {
        state.SkipWithError("set ZOPP_EXPORT_BENCH_SEQUENCE to a sequence with gt/ (zopp synth)");
        return;
    }
    const fs::path dir =
        fs::temp_directory_path() / ("zopp-export-bench-" + std::to_string(::getpid()));
    export_all(state, sequence, dir);
    fs::remove_all(dir);
}
BENCHMARK(BM_ExportSequence)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
