// SPDX-License-Identifier: MIT
// The evaluator at the scale: 200 frames x 100 boxes (detection, distance, tracking),
// 200 frames x 170k points (segmentation), 200 Occ3D grids (occupancy). Metric computation only:
// file reading is measured in io_bench.
#include <cmath>

#include <benchmark/benchmark.h>

#include "bench_cloud.hpp"
#include "zopp/eval/distance_detection.hpp"
#include "zopp/eval/occupancy_metrics.hpp"
#include "zopp/eval/segmentation.hpp"
#include "zopp/eval/tracking.hpp"

namespace zopp {
namespace {

constexpr std::size_t kFrames = 200;
constexpr std::size_t kBoxes = 100;

// 100 vehicles on a 10 x 10 lattice moving along x; predictions are jittered copies, 10%
// missed, plus 10 ghosts per frame, with scores spread over [0, 1].
std::vector<eval::FrameBoxes> box_frames() {
    std::vector<eval::FrameBoxes> frames(kFrames);
    for (std::size_t f = 0; f < kFrames; ++f) {
        for (std::size_t i = 0; i < kBoxes; ++i) {
            const double x =
                -45.0 + 9.0 * static_cast<double>(i % 10) + 0.5 * static_cast<double>(f % 10);
            const double y = -45.0 + 9.0 * static_cast<double>(i / 10);
            const auto id = static_cast<std::uint32_t>(i + 1);
            const std::uint8_t level = i % 7 == 0 ? 2 : 1;
            frames[f].gt.push_back({{{x, y, 0.8}, {4.5, 1.9, 1.6}, 0.0}, 1.0, level, id});
            if (i % 10 == 3) continue;
            const double jitter = 0.3 * std::sin(static_cast<double>(f * 31 + i * 17));
            const double score =
                std::fmod(0.37 * static_cast<double>(i) + 0.11 * static_cast<double>(f), 1.0);
            frames[f].pred.push_back(
                {{{x + jitter, y - 0.5 * jitter, 0.8}, {4.4, 1.9, 1.6}, 0.05 * jitter},
                 score,
                 1,
                 id + (f > 100 && i % 13 == 0 ? 1000U : 0U)});
        }
        for (std::size_t g = 0; g < 10; ++g) {
            frames[f].pred.push_back(
                {{{-40.0 + 8.0 * static_cast<double>(g), 47.0, 0.8}, {4.5, 1.9, 1.6}, 0.0},
                 0.05 * static_cast<double>(g),
                 1,
                 static_cast<std::uint32_t>(5000 + g)});
        }
    }
    return frames;
}

void BM_DetectionIou(benchmark::State& state) {
    const auto frames = box_frames();
    for (auto _ : state)
        benchmark::DoNotOptimize(eval::evaluate_detection(frames, eval::DetectionConfig{}));
}
BENCHMARK(BM_DetectionIou)->Unit(benchmark::kMillisecond);

void BM_DetectionDistance(benchmark::State& state) {
    const auto frames = box_frames();
    for (auto _ : state)
        benchmark::DoNotOptimize(eval::evaluate_distance_detection(frames, eval::DistanceConfig{}));
}
BENCHMARK(BM_DetectionDistance)->Unit(benchmark::kMillisecond);

void BM_Tracking(benchmark::State& state) {
    const auto frames = box_frames();
    for (auto _ : state)
        benchmark::DoNotOptimize(eval::evaluate_tracking(frames, eval::TrackingConfig{}));
}
BENCHMARK(BM_Tracking)->Unit(benchmark::kMillisecond);

void BM_Segmentation(benchmark::State& state) {
    const std::size_t n = bench::waymo_scale_cloud().size();
    std::vector<core::PointLabel> gt(n);
    std::vector<core::PointLabel> pred(n);
    for (std::size_t i = 0; i < n; ++i) {
        gt[i].class_id = static_cast<std::uint16_t>(i % 23);
        pred[i].class_id = static_cast<std::uint16_t>((i % 23 + (i % 5 == 0 ? 1 : 0)) % 23);
    }
    for (auto _ : state) {
        eval::ConfusionMatrix confusion;
        for (std::size_t f = 0; f < kFrames; ++f)
            eval::accumulate_segmentation(gt, pred, {}, confusion);
        benchmark::DoNotOptimize(eval::segmentation_metrics(confusion));
    }
}
BENCHMARK(BM_Segmentation)->Unit(benchmark::kMillisecond);

void BM_Occupancy(benchmark::State& state) {
    const auto [gt, pred] = bench::eval_grids();
    for (auto _ : state) {
        eval::OccupancyAccumulator accumulator;
        for (std::size_t f = 0; f < kFrames; ++f)
            eval::accumulate_occupancy(gt, pred, accumulator);
        benchmark::DoNotOptimize(eval::occupancy_metrics(accumulator));
    }
}
BENCHMARK(BM_Occupancy)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zopp
