// SPDX-License-Identifier: MIT
// Dataset conversion (issue 9): one Waymo frame of ~170k points over 5 lasers and 5 cameras,
// tfrecord to zopp-sequence/1 end to end (record read, range-image decode, points and images
// written, sequence.json and poses.json).
#include <filesystem>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "io/convert/waymo_test_util.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/waymo/tfrecord.hpp"

namespace {

namespace fs = std::filesystem;

void BM_ConvertWaymoFrame(benchmark::State& state) {
    const fs::path dir =
        fs::temp_directory_path() / ("zopp-convert-bench-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::size_t expected = 0;
    const std::string bytes = zopp::test::waymo_bench_frame(expected).SerializeAsString();
    std::vector<std::uint8_t> file;
    zopp::io::waymo::append_tfrecord(
        file, {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
    zopp::io::write_file_atomic(dir / "bench.tfrecord", file);
    for (auto _ : state) {
        state.PauseTiming();
        fs::remove_all(dir / "out");
        state.ResumeTiming();
        zopp::io::convert_dataset("waymo", dir / "bench.tfrecord", dir / "out");
    }
    state.counters["points"] = static_cast<double>(expected);
    fs::remove_all(dir);
}
BENCHMARK(BM_ConvertWaymoFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
