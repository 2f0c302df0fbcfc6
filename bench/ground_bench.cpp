// SPDX-License-Identifier: MIT
// The ground model (zopp/ground/ground_model.hpp) on a ray-cast-like frame: a 32-beam ring
// pattern over a 3 % road out to state.range(0) metres, with walls of returns along both sides.
#include <cmath>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "zopp/ground/ground_model.hpp"

namespace {

std::vector<zopp::core::PointXYZI> frame(double range_m) {
    std::vector<zopp::core::PointXYZI> points;
    for (double r = 3.0; r <= range_m; r *= 1.04) {  // rings spread with range
        for (double az = 0.0; az < 2.0 * std::numbers::pi; az += 0.006) {
            const double x = r * std::cos(az);
            const double y = r * std::sin(az);
            const bool wall = std::abs(y) > 12.0;
            points.push_back({static_cast<float>(x), static_cast<float>(y),
                              static_cast<float>(0.03 * x - 1.8 + (wall ? 1.5 : 0.0)), 0.F});
        }
    }
    return points;
}

void BM_GroundModel(benchmark::State& state) {
    const std::vector<zopp::core::PointXYZI> points = frame(static_cast<double>(state.range(0)));
    const zopp::ground::GroundConfig config;
    for (auto _ : state) {
        zopp::ground::GroundModel g = zopp::ground::build_ground_model(points, config);
        benchmark::DoNotOptimize(g.height_m.data());
    }
    state.counters["points"] = static_cast<double>(points.size());
}
BENCHMARK(BM_GroundModel)->Arg(40)->Arg(80)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
