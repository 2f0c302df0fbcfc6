// SPDX-License-Identifier: MIT
// The lift stage's algorithm on a Waymo-scale frame (170k points, five 1920 x 1280 cameras, ~50
// masks): projection, Algorithm 1, camera merging and DBSCAN; and DBSCAN alone.
#include <algorithm>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "lift_scene.hpp"
#include "zopp/lift/dbscan.hpp"
#include "zopp/lift/lift.hpp"
#include "zopp/lift/neighbourhood.hpp"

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

// The k-distance of one instance (the DBSCAN radius, neighbourhood.hpp): its 4th-neighbour
// distance at 256 sampled points, as lift_points calls it. Arg: the instance's points (a car's
// returns on a 64-beam LiDAR are 200 to 20,000). One thread.
void BM_KDistance(benchmark::State& state) {
    const std::vector<Eigen::Vector3f> points =
        bench::dbscan_cloud(static_cast<std::size_t>(state.range(0)));
    lift::KDistanceWorkspace workspace;
    double spacing_m = 0.0;
    for (auto _ : state) {
        spacing_m = lift::k_distance_quantile_m(points, 4, 0.5, 256, workspace);
        benchmark::DoNotOptimize(spacing_m);
    }
    state.counters["spacing_m"] = spacing_m;
}
BENCHMARK(BM_KDistance)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMicrosecond);

// The same by comparing every pair (the implementation before the grid): the reference figure.
void BM_KDistanceEveryPair(benchmark::State& state) {
    const std::vector<Eigen::Vector3f> points =
        bench::dbscan_cloud(static_cast<std::size_t>(state.range(0)));
    std::vector<float> d2;
    std::vector<float> samples;
    for (auto _ : state) {
        const std::size_t n = points.size();
        const std::size_t step = (n + 255) / 256;
        samples.clear();
        for (std::size_t s = 0; s < n; s += step) {
            d2.clear();
            for (std::size_t j = 0; j < n; ++j)
                if (j != s) d2.push_back((points[j] - points[s]).squaredNorm());
            std::nth_element(d2.begin(), d2.begin() + 3, d2.end());
            samples.push_back(d2[3]);
        }
        const auto mid = static_cast<std::ptrdiff_t>(samples.size() / 2);
        std::nth_element(samples.begin(), samples.begin() + mid, samples.end());
        benchmark::DoNotOptimize(samples.data());
    }
}
BENCHMARK(BM_KDistanceEveryPair)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace zopp
