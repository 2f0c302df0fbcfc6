// SPDX-License-Identifier: MIT
// Box interpretation at the scale: 200 frames x 50 tracks (half parked, half driving at
// 8 m/s), each object seen on the two faces toward the sensor, 0.1 m apart on five rings (about
// 300 points per object per frame, 3 million in all). The parked objects' labels are missing in
// the first quarter of the frames (the 2D stage missed them), where the static extension finds
// them in each frame's LiDAR returns (an obstacle index of every object's points). Algorithm
// only: reading the run folder is io's (io_bench); the indexes are built outside the timing.
// BM_InterpretBoxesTwoPass is the same in the boxes stage's two passes (BoxesInterpretation):
// the tracks boxed, then the frames' indexes handed over one at a time for the extensions.
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "zopp/boxes/interpret.hpp"

namespace zopp {
namespace {

struct Scene {
    std::vector<boxes::FrameContext> frames;
    std::vector<boxes::TrackPoints> tracks;
    std::vector<boxes::ObstacleIndex> indexes;  // frames[i].obstacles, for the second pass
};

Scene make_scene(std::size_t n_frames, std::size_t n_tracks) {
    Scene s;
    s.frames.resize(n_frames);
    for (std::size_t i = 0; i < n_frames; ++i) {
        s.frames[i].timestamp_s = 0.1 * static_cast<double>(i);
        s.frames[i].T_world_vehicle =
            core::SE3::from_yaw(0.0, {8.0 * s.frames[i].timestamp_s, 0.0, 0.0});
        s.frames[i].sensor_vehicle = {1.5, 0.0, 2.0};
    }
    std::vector<std::vector<core::PointXYZI>> clouds(n_frames);
    for (std::size_t k = 0; k < n_tracks; ++k) {
        boxes::TrackPoints t;
        t.id = static_cast<std::uint32_t>(k + 1);
        t.class_id = core::ClassId::kCar;
        const bool moving = k % 2 == 1;
        const double y = (k % 4 < 2) ? -5.0 : 5.0;
        const double x0 = 8.0 * static_cast<double>(k / 2);
        for (std::size_t i = 0; i < n_frames; ++i) {
            const double cx = x0 + (moving ? 8.0 * s.frames[i].timestamp_s : 0.0);
            const Eigen::Vector3d sensor_w =
                s.frames[i].T_world_vehicle * s.frames[i].sensor_vehicle;
            const double near_x = sensor_w.x() < cx ? cx - 2.25 : cx + 2.25;
            const double near_y = y < 0.0 ? y + 0.9 : y - 0.9;
            boxes::ObjectFrame of;
            of.frame = i;
            const core::SE3 T_vehicle_world = s.frames[i].T_world_vehicle.inverse();
            for (double z = 0.3; z < 1.6; z += 0.3) {
                for (double u = -2.25; u <= 2.25; u += 0.1)
                    of.points.push_back(T_vehicle_world * Eigen::Vector3d(cx + u, near_y, z));
                for (double v = -0.9; v <= 0.9; v += 0.1)
                    of.points.push_back(T_vehicle_world * Eigen::Vector3d(near_x, y + v, z));
            }
            for (const Eigen::Vector3d& p : of.points)
                clouds[i].push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z()), 0.0F});
            if (moving || i >= n_frames / 4) t.frames.push_back(std::move(of));
        }
        s.tracks.push_back(std::move(t));
    }
    for (std::size_t i = 0; i < n_frames; ++i) {
        s.frames[i].obstacles = boxes::ObstacleIndex(clouds[i], {});
        s.indexes.push_back(s.frames[i].obstacles);
    }
    return s;
}

void BM_InterpretBoxes(benchmark::State& state) {
    const Scene scene = make_scene(static_cast<std::size_t>(state.range(0)),
                                   static_cast<std::size_t>(state.range(1)));
    const auto completer = completion::make_completer({});
    const boxes::BoxesConfig config;
    for (auto _ : state) {
        const boxes::BoxesResult r =
            boxes::interpret_boxes(scene.tracks, scene.frames, config, *completer);
        benchmark::DoNotOptimize(r.tracks.data());
    }
    state.counters["boxes"] = static_cast<double>(
        boxes::interpret_boxes(scene.tracks, scene.frames, config, *completer).counts.boxes);
}
BENCHMARK(BM_InterpretBoxes)
    ->Args({10, 5})
    ->Args({200, 50})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_InterpretBoxesTwoPass(benchmark::State& state) {
    Scene scene = make_scene(static_cast<std::size_t>(state.range(0)),
                             static_cast<std::size_t>(state.range(1)));
    std::vector<boxes::FrameContext> bare = scene.frames;  // as the stage's: no indexes
    for (boxes::FrameContext& f : bare)
        f.obstacles = boxes::ObstacleIndex();
    const auto completer = completion::make_completer({});
    const boxes::BoxesConfig config;
    std::size_t boxes = 0, held = 0;
    for (auto _ : state) {
        state.PauseTiming();
        std::vector<boxes::ObstacleIndex> indexes = scene.indexes;
        state.ResumeTiming();
        boxes::BoxesInterpretation b(scene.tracks, bare, config, *completer);
        for (std::size_t i = 0; i < indexes.size(); ++i)
            b.add_returns(i, std::move(indexes[i]));
        held = b.max_held_frames();
        const boxes::BoxesResult r = b.finish();
        boxes = r.counts.boxes;
        benchmark::DoNotOptimize(r.tracks.data());
    }
    state.counters["boxes"] = static_cast<double>(boxes);
    state.counters["held_frames"] = static_cast<double>(held);
}
BENCHMARK(BM_InterpretBoxesTwoPass)
    ->Args({10, 5})
    ->Args({200, 50})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace zopp
