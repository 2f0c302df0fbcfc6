// SPDX-License-Identifier: MIT
// The occupancy reconstruction on a Waymo-scale drive: 64 beams x 2650 azimuths (about 170,000
// rays a frame, bench_cloud's pattern) cast into an analytic street (road, facades, poles,
// parked and moving cars), 10 Hz, the ego at 10 m/s. Times only the reconstruction (fusing every
// frame, finalizing, decoding every frame with its visibility masks); the clouds are generated
// outside the timed region, twice (fuse, decode), so memory holds the fused scene and one frame.
//
//   build/bin/occupancy_bench --benchmark_filter=BM_ReconstructSequence/200
//   build/bin/occupancy_bench --benchmark_filter=BM_StreamSequence/1000   (the stage's way)
//
// Besides the phases (setup, fuse, finalize, decode) it reports each decode step in ms per frame
// (decode_<step>_ms: the steps of zopp/occupancy/decode.cpp). 40 frames: a quicker look.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include "zopp/core/box.hpp"
#include "zopp/occupancy/occupancy.hpp"
#include "zopp/occupancy/stream.hpp"

namespace zopp::bench {
namespace {

using core::ClassId;

constexpr double kSpeedMps = 10.0;
constexpr double kRateHz = 10.0;
constexpr double kLidarHeightM = 2.1;

struct Car {
    std::uint32_t id;
    double x0_m;
    double y_m;
    double speed_mps;  ///< 0 = parked
};

// Parked cars every 9 m on both sides, a moving car in each lane every 35 m.
std::vector<Car> cars(std::size_t frames) {
    std::vector<Car> out;
    const double length = kSpeedMps * static_cast<double>(frames) / kRateHz + 160.0;
    std::uint32_t id = 1;
    for (double x = -60.0; x < length; x += 9.0) {
        out.push_back({id++, x, -6.0, 0.0});
        out.push_back({id++, x + 4.0, 6.0, 0.0});
    }
    for (double x = -40.0; x < length; x += 35.0) {
        out.push_back({id++, x, -2.0, 13.0});
        out.push_back({id++, x + 12.0, 2.0, -9.0});
    }
    return out;
}

core::Box3 car_box(const Car& car, std::size_t frame) {
    core::Box3 box;
    const double t = static_cast<double>(frame) / kRateHz;
    box.center = {car.x0_m + car.speed_mps * t, car.y_m, 0.8};
    box.size = {4.6, 1.9, 1.6};
    box.heading_rad = car.speed_mps < 0.0 ? std::numbers::pi : 0.0;
    return box;
}

core::SE3 ego_pose(std::size_t frame) {
    const double x = kSpeedMps * static_cast<double>(frame) / kRateHz;
    return core::SE3::from_yaw(0.02 * std::sin(0.05 * static_cast<double>(frame)),
                               Eigen::Vector3d(x, -2.0, 0.0));
}

std::optional<double> hit_box(const core::Box3& box,
                              const Eigen::Vector3d& o,
                              const Eigen::Vector3d& d) {
    const Eigen::Vector3d ob = o - box.center;  // boxes are axis-aligned here (heading 0 or pi)
    double t0 = 0.0;
    double t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
        const double half = 0.5 * box.size[a == 0 ? 0 : (a == 1 ? 1 : 2)];
        if (std::abs(d[a]) < 1e-12) {
            if (std::abs(ob[a]) > half) return std::nullopt;
            continue;
        }
        double lo = (-half - ob[a]) / d[a];
        double hi = (half - ob[a]) / d[a];
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(t0, lo);
        t1 = std::min(t1, hi);
        if (t0 > t1) return std::nullopt;
    }
    return t0;
}

// One frame's sweep in the vehicle frame, with labels.
void sweep(std::size_t frame,
           const std::vector<Car>& all_cars,
           core::PointCloud& cloud,
           std::vector<core::PointLabel>& labels) {
    const core::SE3 T_world_vehicle = ego_pose(frame);
    const core::SE3 T_vehicle_world = T_world_vehicle.inverse();
    const Eigen::Vector3d o = T_world_vehicle * Eigen::Vector3d(1.5, 0.0, kLidarHeightM);
    std::vector<std::pair<core::Box3, std::uint32_t>> near;
    for (const Car& car : all_cars) {
        const core::Box3 box = car_box(car, frame);
        if ((box.center - o).head<2>().norm() < 80.0) near.emplace_back(box, car.id);
    }
    std::vector<double> poles;  // x of the poles on both sides (y = +-8.5), every 20 m
    for (double x = std::floor((o.x() - 80.0) / 20.0) * 20.0; x < o.x() + 80.0; x += 20.0)
        poles.push_back(x);
    cloud.points.clear();
    labels.clear();
    constexpr int kBeams = 64;
    constexpr int kAzimuths = 2650;
    for (int b = 0; b < kBeams; ++b) {
        const double elevation = (-17.6 + 20.0 * b / (kBeams - 1)) * std::numbers::pi / 180.0;
        for (int a = 0; a < kAzimuths; ++a) {
            const double azimuth = 2.0 * std::numbers::pi * a / kAzimuths;
            const Eigen::Vector3d d =
                T_world_vehicle.rotation() *
                Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
            double best = 75.0;
            core::PointLabel label;
            auto take = [&](double t, ClassId cls, std::uint32_t id) {
                if (t > 1.0 && t < best) {
                    best = t;
                    label = {static_cast<std::uint16_t>(cls), 0, id};
                }
            };
            if (d.z() < 0.0) {
                const double t = -o.z() / d.z();
                const double y = o.y() + t * d.y();
                take(t, std::abs(y) < 7.0 ? ClassId::kRoad : ClassId::kSidewalk, 0);
            }
            if (std::abs(d.y()) > 1e-9) {  // facades at y = +-16
                const double t = ((d.y() > 0.0 ? 16.0 : -16.0) - o.y()) / d.y();
                take(t, ClassId::kBuilding, 0);
            }
            for (const double px : poles) {  // poles: vertical cylinders of radius 0.15 m, 6 m
                for (const double py : {-8.5, 8.5}) {
                    const double ox = o.x() - px;
                    const double oy = o.y() - py;
                    const double qa = d.x() * d.x() + d.y() * d.y();
                    const double qb = 2.0 * (ox * d.x() + oy * d.y());
                    const double qc = ox * ox + oy * oy - 0.15 * 0.15;
                    const double disc = qb * qb - 4.0 * qa * qc;
                    if (disc < 0.0 || qa < 1e-12) continue;
                    const double t = (-qb - std::sqrt(disc)) / (2.0 * qa);
                    if (o.z() + t * d.z() < 6.0) take(t, ClassId::kPole, 0);
                }
            }
            for (const auto& [box, id] : near) {
                const auto t = hit_box(box, o, d);
                if (t) take(*t, ClassId::kCar, id);
            }
            if (best >= 75.0) continue;
            const Eigen::Vector3d p = T_vehicle_world * Eigen::Vector3d(o + best * d);
            cloud.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                    static_cast<float>(p.z()), 0.2F});
            labels.push_back(label);
        }
    }
}

double process_cpu_seconds() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    auto seconds = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double peak_rss_mb() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return 0.0;
}

// The drive: one LiDAR, five cameras, the ego's poses, the cars' tracks.
struct BenchDrive {
    core::SequenceInfo info;
    std::vector<core::FramePose> poses;
    std::vector<Car> cars;
    std::vector<core::Track> tracks;
};

BenchDrive bench_drive(std::size_t frames) {
    BenchDrive d;
    core::SequenceInfo& info = d.info;
    info.name = "bench";
    info.frame_count = frames;
    info.lidars.push_back(
        {"TOP", core::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0.0, kLidarHeightM))});
    // Five cameras, Waymo's layout and 1920 x 1280 images (max_camera_rays bounds the rays).
    for (int c = 0; c < 5; ++c) {
        const double yaw = (c - 2) * std::numbers::pi / 4.0;
        Eigen::Matrix3d R_vehicle_camera;
        const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0);
        const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0.0);
        R_vehicle_camera.col(0) = right;
        R_vehicle_camera.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
        R_vehicle_camera.col(2) = forward;
        info.cameras.push_back({"CAM" + std::to_string(c),
                                core::PinholeCamera(1920, 1280, {2000.0, 2000.0, 959.5, 639.5}),
                                core::SE3(R_vehicle_camera, Eigen::Vector3d(1.5, 0.0, 1.6))});
    }
    d.poses.resize(frames);
    for (std::size_t f = 0; f < frames; ++f)
        d.poses[f] = {f, static_cast<double>(f) / kRateHz, ego_pose(f)};
    d.cars = cars(frames);
    for (const Car& car : d.cars) {
        core::Track track;
        track.id = car.id;
        track.class_id = ClassId::kCar;
        track.motion =
            car.speed_mps != 0.0 ? core::MotionState::kDynamic : core::MotionState::kStatic;
        for (std::size_t f = 0; f < frames; ++f) {
            const core::Box3 box =
                core::transform_box(d.poses[f].T_world_vehicle.inverse(), car_box(car, f));
            if (box.center.head<2>().norm() < 80.0) track.boxes.push_back({f, box, 1.0, 10, 0});
        }
        if (!track.boxes.empty()) d.tracks.push_back(std::move(track));
    }
    return d;
}

void BM_ReconstructSequence(benchmark::State& state) {
    const auto frames = static_cast<std::size_t>(state.range(0));
    const BenchDrive d = bench_drive(frames);
    const core::SequenceInfo& info = d.info;
    const std::vector<core::FramePose>& poses = d.poses;
    const std::vector<Car>& all_cars = d.cars;
    const std::vector<core::Track>& tracks = d.tracks;
    std::vector<core::PointCloud> clouds(1);
    std::vector<core::PointLabel> labels;
    double occupied = 0.0;
    for (auto _ : state) {
        double seconds = 0.0;
        std::array<double, 4> phase{};  // setup, fuse, finalize, decode
        std::size_t current = 0;
        double cpu_seconds = 0.0;
        auto timed = [&](auto&& work) {
            const double cpu_start = process_cpu_seconds();
            const auto start = std::chrono::steady_clock::now();
            work();
            cpu_seconds += process_cpu_seconds() - cpu_start;
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            seconds += s;
            phase[current] += s;
        };
        std::optional<occupancy::SceneReconstruction> scene;
        occupancy::DecodeProfile profile;
        timed([&] { scene.emplace(occupancy::OccupancyConfig{}, info, poses, tracks); });
        current = 1;
        for (std::size_t f = 0; f < frames; ++f) {
            sweep(f, all_cars, clouds[0], labels);
            timed([&] { scene->integrate(f, clouds, labels); });
        }
        current = 2;
        timed([&] { scene->finalize(); });
        current = 3;
        for (std::size_t f = 0; f < frames; ++f) {
            sweep(f, all_cars, clouds[0], labels);
            timed([&] {
                const core::OccupancyGrid grid = scene->decode(f, clouds, profile);
                benchmark::DoNotOptimize(grid.semantics.data());
                occupied = static_cast<double>(
                    grid.num_voxels() - static_cast<std::size_t>(std::count(
                                            grid.semantics.begin(), grid.semantics.end(), 0)));
            });
        }
        state.SetIterationTime(seconds);
        state.counters["ms_per_frame"] = 1e3 * seconds / static_cast<double>(frames);
        // CPU time of all threads: what the work costs, whatever else shares the machine.
        state.counters["cpu_ms_per_frame"] = 1e3 * cpu_seconds / static_cast<double>(frames);
        const double per_frame_ms = 1e3 / static_cast<double>(frames);
        state.counters["setup_ms"] = 1e3 * phase[0];
        state.counters["fuse_ms_per_frame"] = phase[1] * per_frame_ms;
        state.counters["finalize_ms"] = 1e3 * phase[2];
        state.counters["decode_ms_per_frame"] = phase[3] * per_frame_ms;
        state.counters["surfels"] = static_cast<double>(scene->stats().static_surfels);
        // Each decode step on its own (ms per frame): where the decode's time goes.
        for (const auto& [step, step_seconds] : profile.seconds)
            state.counters["decode_" + step + "_ms"] = step_seconds * per_frame_ms;
    }
    state.counters["points_per_frame"] = static_cast<double>(clouds[0].size());
    state.counters["occupied_last_frame"] = occupied;
    state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_ReconstructSequence)
    ->Arg(3)
    ->Arg(40)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1);

// The same drive streamed (occupancy/stream.hpp: what the occupancy stage runs), the sweeps
// generated in the read callback and not timed (each frame is read three times). Memory: the
// live world (peak_live_cells, peak_live_surfels) and the process's peak RSS, flat in frames.
void BM_StreamSequence(benchmark::State& state) {
    const auto frames = static_cast<std::size_t>(state.range(0));
    const BenchDrive d = bench_drive(frames);
    for (auto _ : state) {
        double read_seconds = 0.0;
        double read_cpu_seconds = 0.0;
        occupancy::StreamCallbacks io;
        io.read = [&](std::size_t f, bool with_labels) {
            const double cpu_start = process_cpu_seconds();
            const auto start = std::chrono::steady_clock::now();
            occupancy::FrameInput in;
            in.clouds.resize(1);
            sweep(f, d.cars, in.clouds[0], in.labels);
            if (!with_labels) in.labels = {};
            read_cpu_seconds += process_cpu_seconds() - cpu_start;
            read_seconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            return in;
        };
        io.write = [](std::size_t, const core::OccupancyGrid& grid) {
            benchmark::DoNotOptimize(grid.semantics.data());
        };
        const double cpu_start = process_cpu_seconds();
        const auto start = std::chrono::steady_clock::now();
        const occupancy::StreamStats stats =
            occupancy::reconstruct_streamed({}, d.info, d.poses, d.tracks, io);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
            read_seconds;
        const double cpu_seconds = process_cpu_seconds() - cpu_start - read_cpu_seconds;
        state.SetIterationTime(seconds);
        state.counters["ms_per_frame"] = 1e3 * seconds / static_cast<double>(frames);
        state.counters["cpu_ms_per_frame"] = 1e3 * cpu_seconds / static_cast<double>(frames);
        state.counters["surfels"] = static_cast<double>(stats.reconstruction.static_surfels);
        state.counters["peak_live_cells"] = static_cast<double>(stats.peak_live_cells);
        state.counters["peak_live_surfels"] = static_cast<double>(stats.peak_live_surfels);
        state.counters["max_decode_lag"] = static_cast<double>(stats.max_decode_lag);
    }
    state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_StreamSequence)
    ->Arg(3)
    ->Arg(40)
    ->Arg(200)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1);

}  // namespace
}  // namespace zopp::bench
