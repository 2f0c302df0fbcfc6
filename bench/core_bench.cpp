// SPDX-License-Identifier: MIT
// Core geometry on a Waymo-scale sweep: the inner loops of every later stage.
#include <benchmark/benchmark.h>

#include "bench_cloud.hpp"
#include "zopp/core/box.hpp"
#include "zopp/core/camera.hpp"

namespace zopp {
namespace {

// Vehicle frame -> camera frame (OpenCV axes) of a front camera at 1.6 m.
core::SE3 front_camera_from_vehicle() {
    Eigen::Matrix3d R_vehicle_camera;
    R_vehicle_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    return core::SE3(R_vehicle_camera, {1.5, 0.0, 1.6}).inverse();
}

void BM_ProjectSweepIntoCamera(benchmark::State& state) {
    const core::PointCloud cloud = bench::waymo_scale_cloud();
    const core::Distortion distortion{
        core::DistortionModel::kRadialTangential, 0.04, -0.33, 0.0006, -0.0003, 0.0};
    const core::PinholeCamera camera(1920, 1280, {2055.0, 2055.0, 940.0, 640.0},
                                     state.range(0) ? distortion : core::Distortion{});
    const core::SE3 T_camera_vehicle = front_camera_from_vehicle();
    for (auto _ : state) {
        std::size_t in_image = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const auto pixel = camera.project(T_camera_vehicle * cloud.xyz(i).eval());
            in_image += pixel && camera.in_image(*pixel) ? 1U : 0U;
        }
        benchmark::DoNotOptimize(in_image);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
    state.SetLabel(state.range(0) ? "radtan" : "pinhole");
}
BENCHMARK(BM_ProjectSweepIntoCamera)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PointsInBox(benchmark::State& state) {
    const core::PointCloud cloud = bench::waymo_scale_cloud();
    const core::PointInBox in_box(core::Box3{{12.0, -3.0, 0.9}, {4.6, 1.9, 1.7}, 0.4});
    for (auto _ : state) {
        std::size_t inside = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            inside += in_box(cloud.xyz(i).cast<double>()) ? 1U : 0U;
        }
        benchmark::DoNotOptimize(inside);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_PointsInBox)->Unit(benchmark::kMillisecond);

void BM_TransformSweepToWorld(benchmark::State& state) {
    const core::PointCloud cloud = bench::waymo_scale_cloud();
    const core::SE3 T_world_vehicle = core::SE3::from_yaw(0.7, {1234.5, -876.25, 12.0});
    std::vector<Eigen::Vector3d> world(cloud.size());
    for (auto _ : state) {
        for (std::size_t i = 0; i < cloud.size(); ++i)
            world[i] = T_world_vehicle * cloud.xyz(i).eval();
        benchmark::DoNotOptimize(world.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_TransformSweepToWorld)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zopp
