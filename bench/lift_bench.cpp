// SPDX-License-Identifier: MIT
// The lift stage's algorithm on a Waymo-scale frame (170k points, five 1920 x 1280 cameras, ~50
// masks): projection, Algorithm 1, camera merging and DBSCAN; and DBSCAN alone.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "lift_scene.hpp"
#include "zopp/lift/dbscan.hpp"
#include "zopp/lift/lift.hpp"

namespace zopp {
namespace {

const bench::LiftScene& scene() {
    static const bench::LiftScene s = bench::make_lift_scene();
    return s;
}

// Arg: the thread count.
void BM_LiftWaymoFrame(benchmark::State& state) {
    const bench::LiftScene& s = scene();
    const std::vector<lift::LiftCamera> cameras = s.lift_cameras();
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                static_cast<std::size_t>(state.range(0)));
    lift::LiftWorkspace workspace;
    lift::LiftResult result;
    const lift::LiftConfig config;
    for (auto _ : state) {
        lift::lift_points(s.points, cameras, config, result, workspace);
        benchmark::DoNotOptimize(result.labels.data());
    }
    state.counters["points"] = static_cast<double>(s.points.size());
    state.counters["masks"] = static_cast<double>(s.num_masks);
    state.counters["in_view"] = static_cast<double>(result.counts.in_view);
    state.counters["things"] = static_cast<double>(result.counts.thing_points);
    state.counters["parallax_removed"] = static_cast<double>(result.counts.parallax_removed);
}
BENCHMARK(BM_LiftWaymoFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: points; one thread.
void BM_Dbscan(benchmark::State& state) {
    const std::vector<Eigen::Vector3f> points =
        bench::dbscan_cloud(static_cast<std::size_t>(state.range(0)));
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    lift::DbscanWorkspace workspace;
    lift::DbscanResult result;
    for (auto _ : state) {
        lift::dbscan(points, lift::DbscanConfig{}, result, workspace);
        benchmark::DoNotOptimize(result.labels.data());
    }
    state.counters["clusters"] = result.num_clusters;
}
BENCHMARK(BM_Dbscan)->Arg(2000)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zopp
