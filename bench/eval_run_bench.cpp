// SPDX-License-Identifier: MIT
// zopp eval end to end (file reading included) on a Waymo-scale fixture: per frame 100 vehicle
// tracks, a 170k-point sweep with per-point labels, an Occ3D grid; five cameras for the
// camera-restricted segmentation. The argument is the number of frames (200 = the issue's
// scale; ctest's smoke run uses 5). The fixture is written once per process under /tmp.
#include <cmath>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "bench_cloud.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/commands/evaluate.hpp"

namespace zopp {
namespace {

core::SequenceInfo fixture_info(std::size_t frames) {
    core::SequenceInfo info;
    info.name = "eval_bench";
    info.frame_count = frames;
    info.lidars.push_back({"TOP", core::SE3(Eigen::Matrix3d::Identity(), {1.4, 0.0, 2.1})});
    Eigen::Matrix3d R_vehicle_camera;
    R_vehicle_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const char* names[5] = {"FRONT", "FRONT_LEFT", "FRONT_RIGHT", "SIDE_LEFT", "SIDE_RIGHT"};
    const double yaws[5] = {0.0, 0.8, -0.8, 1.6, -1.6};
    for (int c = 0; c < 5; ++c) {
        info.cameras.push_back(
            {names[c], core::PinholeCamera(1920, c < 3 ? 1280 : 886, {2055, 2055, 960, 640}),
             core::SE3::from_yaw(yaws[c], {1.5, 0.0, 1.6}) *
                 core::SE3(R_vehicle_camera, Eigen::Vector3d::Zero())});
    }
    return info;
}

std::filesystem::path fixture(std::size_t frames) {
    const auto root =
        std::filesystem::temp_directory_path() / ("zopp-eval-bench-" + std::to_string(frames));
    if (std::filesystem::exists(root / "done")) return root;
    std::filesystem::remove_all(root);
    const core::SequenceInfo info = fixture_info(frames);
    const auto seq = root / "seq";
    io::write_sequence_info(seq, info);
    std::vector<core::FramePose> poses;
    for (std::size_t f = 0; f < frames; ++f)
        poses.push_back({f, 0.1 * static_cast<double>(f), core::SE3()});
    io::write_poses(seq, poses);
    const core::PointCloud cloud = bench::waymo_scale_cloud();
    std::vector<core::PointLabel> gt_labels(cloud.size());
    std::vector<core::PointLabel> pred_labels(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        gt_labels[i].class_id = static_cast<std::uint16_t>(1 + i % 22);
        pred_labels[i].class_id = static_cast<std::uint16_t>(i % 9 == 0 ? 18 : 1 + i % 22);
    }
    const auto [gt_grid, pred_grid] = bench::eval_grids();
    std::vector<core::Track> gt_tracks;
    std::vector<core::Track> pred_tracks;
    for (std::uint32_t t = 0; t < 100; ++t) {
        core::Track gt{t + 1, core::ClassId::kCar, core::MotionState::kDynamic, {}};
        core::Track pred = gt;
        pred.boxes.clear();
        for (std::size_t f = 0; f < frames; ++f) {
            const double x = -45.0 + 9.0 * (t % 10) + 0.3 * static_cast<double>(f % 20);
            const double y = -45.0 + 9.0 * (t / 10);
            gt.boxes.push_back({f, {{x, y, 0.8}, {4.5, 1.9, 1.6}, 0.0}, 1.0, 50, 0});
            if (t % 10 == 3) continue;
            const double jitter = 0.3 * std::sin(static_cast<double>(f * 31 + t * 17));
            pred.boxes.push_back({f,
                                  {{x + jitter, y, 0.8}, {4.4, 1.9, 1.6}, 0.05 * jitter},
                                  std::fmod(0.37 * t + 0.011 * static_cast<double>(f), 1.0),
                                  0,
                                  0});
        }
        gt_tracks.push_back(gt);
        pred_tracks.push_back(pred);
    }
    io::write_boxes(seq / "gt" / "boxes.json", gt_tracks);
    io::write_boxes(root / "run" / "boxes.json", pred_tracks);
    for (std::size_t f = 0; f < frames; ++f) {
        const std::string stem = io::frame_stem(f);
        io::write_lidar_file(io::lidar_file(seq, f, "TOP"), cloud);
        io::write_point_labels(seq / "gt" / "points" / (stem + ".bin"), gt_labels);
        io::write_point_labels(root / "run" / "points" / (stem + ".bin"), pred_labels);
        io::write_occupancy(seq / "gt" / "occupancy" / (stem + ".npz"), gt_grid);
        io::write_occupancy(root / "run" / "occupancy" / (stem + ".npz"), pred_grid);
    }
    io::write_boxes(root / "done", {});
    return root;
}

void BM_EvaluateRun(benchmark::State& state) {
    const auto frames = static_cast<std::size_t>(state.range(0));
    const auto root = fixture(frames);
    const std::string task =
        state.range(1) == 0
            ? ""
            : std::vector<std::string>{"", "det", "track", "seg",
                                       "occ"}[static_cast<std::size_t>(state.range(1))];
    commands::EvalOptions options{root / "seq", root / "run", {}, false};
    if (!task.empty()) options.tasks = {task};
    for (auto _ : state)
        benchmark::DoNotOptimize(commands::evaluate_run(options));
    state.SetLabel(task.empty() ? "all tasks" : task);
}
// (frames, task): task 0 = all, 1 det, 2 track, 3 seg (+ seg_camera), 4 occ.
BENCHMARK(BM_EvaluateRun)
    ->Args({5, 0})
    ->Args({200, 0})
    ->Args({200, 1})
    ->Args({200, 2})
    ->Args({200, 3})
    ->Args({200, 4})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace zopp
