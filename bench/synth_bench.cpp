// SPDX-License-Identifier: MIT
// zopp::synth: the cost of one frame of the default scenario (LiDAR, five cameras, occupancy,
// parallax counts), of its parts, and of generating the world.
#include <benchmark/benchmark.h>

#include "zopp/synth/camera_render.hpp"
#include "zopp/synth/frame.hpp"
#include "zopp/synth/lidar.hpp"
#include "zopp/synth/occupancy_truth.hpp"
#include "zopp/synth/scene.hpp"
#include "zopp/synth/world.hpp"

namespace {

namespace synth = zopp::synth;

const synth::World& default_world() {
    static const synth::World world = synth::generate_world(synth::Scenario{}, 1);
    return world;
}

void BM_GenerateWorld(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(synth::generate_world(synth::Scenario{}, 1));
    }
}
BENCHMARK(BM_GenerateWorld)->Unit(benchmark::kMillisecond);

// The whole frame: what `zopp synth` computes per frame before writing files.
void BM_GenerateFrame(benchmark::State& state) {
    const synth::World& world = default_world();
    const auto rays = synth::camera_ray_tables(world);
    std::size_t frame = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(synth::generate_frame(world, frame, rays));
        frame = (frame + 1) % world.frame_count;
    }
}
BENCHMARK(BM_GenerateFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Lidar(benchmark::State& state) {
    const synth::World& world = default_world();
    const synth::Scene scene(world, 10);
    for (auto _ : state) {
        benchmark::DoNotOptimize(synth::simulate_lidar(scene));
    }
}
BENCHMARK(BM_Lidar)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Camera(benchmark::State& state) {
    const synth::World& world = default_world();
    const synth::Scene scene(world, 10);
    const auto rays = synth::pixel_rays(world.sensors.cameras[0].model);
    for (auto _ : state) {
        benchmark::DoNotOptimize(synth::render_camera(scene, 0, rays));
    }
}
BENCHMARK(BM_Camera)->Unit(benchmark::kMillisecond)->UseRealTime();

// Occupancy truth and parallax counts, given the frame's sensor data.
void BM_OccupancyAndParallax(benchmark::State& state) {
    const synth::World& world = default_world();
    const synth::Scene scene(world, 10);
    const auto rays = synth::camera_ray_tables(world);
    const synth::LidarSweep sweep = synth::simulate_lidar(scene);
    std::vector<synth::CameraView> views;
    for (std::size_t c = 0; c < rays.size(); ++c)
        views.push_back(synth::render_camera(scene, c, rays[c]));
    for (auto _ : state) {
        if (state.range(0) == 0) {
            benchmark::DoNotOptimize(synth::occupancy_truth(scene, sweep, views, rays));
        } else {
            benchmark::DoNotOptimize(
                synth::count_parallax(scene, sweep.cloud, sweep.labels, views, 0.5));
        }
    }
}
BENCHMARK(BM_OccupancyAndParallax)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
