// SPDX-License-Identifier: MIT
// zopp's DBSCAN against Open3D's PointCloud::ClusterDBSCAN on the same clouds (eps 0.3 m, 5
// points). Built only where Debian's libopen3d-dev is installed; the project does not depend on
// it. Each run first checks that both give the same labels (counter labels_equal = 1, and
// mismatches = the number of points whose labels differ).
#include <open3d/geometry/PointCloud.h>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "lift_scene.hpp"
#include "zopp/lift/dbscan.hpp"

namespace zopp {
namespace {

constexpr double kEps = 0.3;
constexpr std::size_t kMinPoints = 5;

open3d::geometry::PointCloud to_open3d(const std::vector<Eigen::Vector3f>& points) {
    open3d::geometry::PointCloud cloud;
    for (const Eigen::Vector3f& p : points)
        cloud.points_.push_back(p.cast<double>());
    return cloud;
}

void BM_ZoppDbscan(benchmark::State& state) {
    const auto points = bench::dbscan_cloud(static_cast<std::size_t>(state.range(0)));
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    lift::DbscanWorkspace workspace;
    lift::DbscanResult result;
    for (auto _ : state) {
        lift::dbscan(points, lift::DbscanConfig{kEps, kMinPoints}, result, workspace);
        benchmark::DoNotOptimize(result.labels.data());
    }
    const std::vector<int> open3d_labels = to_open3d(points).ClusterDBSCAN(kEps, kMinPoints);
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
        mismatches += open3d_labels[i] != result.labels[i] ? 1U : 0U;
    state.counters["clusters"] = result.num_clusters;
    state.counters["mismatches"] = static_cast<double>(mismatches);
    state.counters["labels_equal"] = mismatches == 0 ? 1.0 : 0.0;
}
BENCHMARK(BM_ZoppDbscan)->Arg(2000)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Open3dClusterDbscan(benchmark::State& state) {
    const auto points = bench::dbscan_cloud(static_cast<std::size_t>(state.range(0)));
    const open3d::geometry::PointCloud cloud = to_open3d(points);
    for (auto _ : state) {
        const std::vector<int> labels = cloud.ClusterDBSCAN(kEps, kMinPoints);
        benchmark::DoNotOptimize(labels.data());
    }
}
BENCHMARK(BM_Open3dClusterDbscan)
    ->Arg(2000)
    ->Arg(20000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zopp
