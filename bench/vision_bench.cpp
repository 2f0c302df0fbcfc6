// SPDX-License-Identifier: MIT
// The 2D stage's algorithms: multi-view association (the target: 200 frames x 5 cameras
// x 50 objects under 1 s) and the oracle's SAM-Track emulation of one camera.
#include <cmath>

#include <benchmark/benchmark.h>

#include "zopp/associate/association.hpp"
#include "zopp/vision/oracle.hpp"
#include "zopp/vision/random.hpp"

namespace {

using zopp::associate::Observation;
using zopp::associate::TrackObservations;

// objects objects around the car, each seen by the cameras whose sector holds it (5 cameras of
// 72 degrees with 5 degrees of overlap), one track per (object, camera) with an id switch
// halfway for every 4th object, 20 LiDAR points per observation.
std::vector<TrackObservations> make_tracks(std::size_t frames,
                                           std::size_t cameras,
                                           std::size_t objects) {
    std::vector<TrackObservations> tracks;
    const double sector = 2.0 * M_PI / static_cast<double>(cameras);
    for (std::size_t o = 0; o < objects; ++o) {
        const double az0 = -M_PI + sector * static_cast<double>(o) * static_cast<double>(cameras) /
                                       static_cast<double>(objects);
        std::vector<float> e(32);
        for (std::size_t i = 0; i < e.size(); ++i)
            e[i] = static_cast<float>(zopp::vision::gaussian(zopp::vision::hash_key({o, i})));
        for (std::size_t c = 0; c < cameras; ++c) {
            const double centre = -M_PI + sector * (static_cast<double>(c) + 0.5);
            const double half = 0.5 * sector + 0.05;
            for (int part = 0; part < (o % 4 == 0 ? 2 : 1); ++part) {
                TrackObservations t;
                t.camera = c;
                t.id = static_cast<std::uint16_t>(o * 2 + static_cast<std::size_t>(part) + 1);
                t.class_id = zopp::core::ClassId::kCar;
                t.embedding = e;
                for (std::size_t f = 0; f < frames; ++f) {
                    if (o % 4 == 0 && (f < frames / 2) != (part == 0)) continue;
                    const double az = az0 + 0.002 * static_cast<double>(f);
                    if (std::abs(std::remainder(az - centre, 2.0 * M_PI)) > half) continue;
                    Observation ob;
                    ob.frame = static_cast<std::uint32_t>(f);
                    ob.azimuth_left_rad = az + 0.02;
                    ob.azimuth_right_rad = az - 0.02;
                    for (std::uint32_t p = 0; p < 20; ++p)
                        ob.points.push_back(static_cast<std::uint32_t>(o * 100 + p));
                    ob.median_world =
                        Eigen::Vector3d(10.0 * std::cos(az), 10.0 * std::sin(az), 1.0);
                    t.frames.push_back(std::move(ob));
                }
                if (!t.frames.empty()) tracks.push_back(std::move(t));
            }
        }
    }
    return tracks;
}

void BM_Associate(benchmark::State& state) {
    const auto tracks = make_tracks(static_cast<std::size_t>(state.range(0)), 5,
                                    static_cast<std::size_t>(state.range(1)));
    zopp::associate::AssociationConfig config;
    config.method = state.range(2) ? zopp::associate::Method::k3d : zopp::associate::Method::kPaper;
    for (auto _ : state) {
        const auto result = zopp::associate::associate_tracks(config, tracks);
        benchmark::DoNotOptimize(result.num_objects);
    }
    state.counters["tracks"] = static_cast<double>(tracks.size());
}
BENCHMARK(BM_Associate)
    ->Args({20, 10, 1})
    ->Args({200, 50, 0})
    ->Args({200, 50, 1})
    ->Args({200, 250, 1})  // 50 objects in every camera
    ->Unit(benchmark::kMillisecond);

void BM_OracleCamera(benchmark::State& state) {
    const std::size_t frames = static_cast<std::size_t>(state.range(0));
    std::vector<zopp::core::Image16> instance(frames);
    std::vector<zopp::core::Image8> semantic(frames);
    for (std::size_t f = 0; f < frames; ++f) {
        instance[f] = {320, 200, std::vector<std::uint16_t>(64000, 0)};
        semantic[f] = {320, 200, 1, std::vector<std::uint8_t>(64000, 18)};
        for (std::size_t o = 1; o <= 20; ++o)
            for (int y = 80; y < 80 + static_cast<int>(o) * 3; ++y)
                for (int x = static_cast<int>(o) * 15; x < static_cast<int>(o) * 15 + 12; ++x)
                    instance[f].pixels[static_cast<std::size_t>(y * 320 + x)] =
                        static_cast<std::uint16_t>(o);
    }
    std::vector<std::pair<std::uint32_t, zopp::core::ClassId>> classes;
    for (std::uint32_t o = 1; o <= 20; ++o)
        classes.emplace_back(o, zopp::core::ClassId::kCar);
    const zopp::vision::OracleConfig config;
    for (auto _ : state) {
        const auto result = zopp::vision::emulate_camera(config, 0, {instance, semantic, classes});
        benchmark::DoNotOptimize(result.tracks.size());
    }
}
BENCHMARK(BM_OracleCamera)->Arg(5)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
