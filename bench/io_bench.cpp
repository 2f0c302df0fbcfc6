// SPDX-License-Identifier: MIT
// File formats at Waymo scale: a LiDAR sweep and an Occ3D grid, written and read back.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "bench_cloud.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/occupancy_io.hpp"

namespace zopp {
namespace {

std::filesystem::path scratch(const char* name) {
    return std::filesystem::temp_directory_path() / (std::string("zopp-bench-") + name);
}

void BM_ReadLidarFile(benchmark::State& state) {
    const auto path = scratch("sweep.bin");
    io::write_lidar_file(path, bench::waymo_scale_cloud());
    for (auto _ : state)
        benchmark::DoNotOptimize(io::read_lidar_file(path));
    state.SetBytesProcessed(state.iterations() *
                            static_cast<std::int64_t>(std::filesystem::file_size(path)));
    std::filesystem::remove(path);
}
BENCHMARK(BM_ReadLidarFile)->Unit(benchmark::kMillisecond);

// A plausible frame: ground everywhere, some occupied columns, half the grid camera-visible.
core::OccupancyGrid typical_grid() {
    core::OccupancyGrid grid = core::OccupancyGrid::empty(core::GridSpec{});
    for (std::size_t x = 0; x < grid.dims[0]; ++x) {
        for (std::size_t y = 0; y < grid.dims[1]; ++y) {
            grid.semantics[grid.index(x, y, 2)] = 18;
            if ((x * 7 + y * 3) % 23 == 0) grid.semantics[grid.index(x, y, 5)] = 14;
            for (std::size_t z = 0; z < grid.dims[2]; ++z)
                grid.mask_camera[grid.index(x, y, z)] = x > 100;
        }
    }
    return grid;
}

void BM_WriteOccupancyNpz(benchmark::State& state) {
    const auto path = scratch("occ.npz");
    const core::OccupancyGrid grid = typical_grid();
    const auto level = static_cast<int>(state.range(0));
    for (auto _ : state)
        io::write_occupancy(path, grid, level);
    state.counters["file_kB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
    std::filesystem::remove(path);
}
// Deflate level 0 (stored), 1 (zopp's default), 6 (zlib's and np.savez_compressed's default).
BENCHMARK(BM_WriteOccupancyNpz)->Arg(0)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

// The same without the file: encoding alone, so disk and fsync do not blur the comparison.
void BM_EncodeOccupancyNpz(benchmark::State& state) {
    const core::OccupancyGrid grid = typical_grid();
    const std::vector<std::size_t> shape{grid.dims[0], grid.dims[1], grid.dims[2]};
    const std::vector<std::size_t> flow_shape{grid.dims[0], grid.dims[1], grid.dims[2], 2};
    const io::NpzEntries entries{
        {"semantics", io::NpyArray::from<std::uint8_t>(shape, grid.semantics)},
        {"mask_lidar", io::NpyArray::from<std::uint8_t>(shape, grid.mask_lidar)},
        {"mask_camera", io::NpyArray::from<std::uint8_t>(shape, grid.mask_camera)},
        {"flow", io::NpyArray::from<float>(flow_shape, grid.flow)}};
    std::size_t bytes = 0;
    for (auto _ : state) {
        bytes = io::encode_npz(entries, static_cast<int>(state.range(0))).size();
        benchmark::DoNotOptimize(bytes);
    }
    state.counters["file_kB"] = static_cast<double>(bytes) / 1e3;
}
BENCHMARK(BM_EncodeOccupancyNpz)->Arg(0)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_ReadOccupancyNpz(benchmark::State& state) {
    const auto path = scratch("occ-read.npz");
    io::write_occupancy(path, typical_grid());
    for (auto _ : state)
        benchmark::DoNotOptimize(io::read_occupancy(path));
    std::filesystem::remove(path);
}
BENCHMARK(BM_ReadOccupancyNpz)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zopp

#include "zopp/io/boxes_io.hpp"

namespace zopp {
namespace {

// boxes.json at the evaluator's scale: 100 tracks x 200 frames = 20,000 boxes.
void BM_ReadBoxesJson(benchmark::State& state) {
    std::vector<core::Track> tracks;
    for (std::uint32_t t = 0; t < 100; ++t) {
        core::Track track{t + 1, core::ClassId::kCar, core::MotionState::kDynamic, {}};
        for (std::size_t f = 0; f < 200; ++f) {
            const double x = 0.37 * static_cast<double>(t) + 0.1 * static_cast<double>(f);
            track.boxes.push_back({f, {{x, -0.5 * x, 0.8}, {4.5, 1.9, 1.6}, 0.01 * x}, 0.9, 40, 1});
        }
        tracks.push_back(std::move(track));
    }
    const auto path = scratch("boxes.json");
    io::write_boxes(path, tracks);
    for (auto _ : state)
        benchmark::DoNotOptimize(io::read_boxes(path, 200));
    state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    std::filesystem::remove(path);
}
BENCHMARK(BM_ReadBoxesJson)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zopp
