// SPDX-License-Identifier: MIT
#include "zopp/io/npz.hpp"

#include <cstdlib>
#include <fstream>
#include <sys/wait.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/occupancy_io.hpp"

namespace zopp::io {
namespace {

using ::testing::HasSubstr;

TEST(Npy, HeaderIsNumpysLayout) {
    const std::vector<std::uint8_t> values{1, 2, 3, 4, 5, 6};
    const std::vector<std::uint8_t> bytes =
        encode_npy(NpyArray::from<std::uint8_t>({2, 3}, values));
    // Magic, version 1.0, little-endian header length, then the dict padded to 64 bytes.
    ASSERT_GE(bytes.size(), 64U + 6U);
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 6), "\x93NUMPY");
    EXPECT_EQ(bytes[6], 1);
    EXPECT_EQ(bytes[7], 0);
    const std::size_t header_length = bytes[8] | (bytes[9] << 8);
    EXPECT_EQ((10 + header_length) % 64, 0U);
    const std::string header(bytes.begin() + 10,
                             bytes.begin() + 10 + static_cast<long>(header_length));
    EXPECT_THAT(header, ::testing::StartsWith(
                            "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), }"));
    EXPECT_EQ(header.back(), '\n');
    EXPECT_EQ(std::vector<std::uint8_t>(bytes.end() - 6, bytes.end()), values);
}

TEST(Npy, OneDimensionalShapeHasTrailingComma) {
    const std::vector<float> values{1.5F};
    const auto bytes = encode_npy(NpyArray::from<float>({1}, values));
    EXPECT_NE(std::string(bytes.begin(), bytes.end()).find("'shape': (1,)"), std::string::npos);
    const NpyArray back = decode_npy(bytes);
    EXPECT_EQ(back.shape, std::vector<std::size_t>{1});
    EXPECT_EQ(back.as<float>(), values);
}

TEST(Npy, RejectsMismatchedData) {
    std::vector<std::uint8_t> bytes =
        encode_npy(NpyArray::from<float>({4}, std::vector<float>(4, 1.0F)));
    bytes.pop_back();
    EXPECT_THROW((void)decode_npy(bytes), std::invalid_argument);
    bytes[0] = 'X';
    EXPECT_THROW((void)decode_npy(bytes), std::invalid_argument);
}

NpzEntries sample_entries() {
    std::vector<std::uint8_t> semantics(2 * 3 * 4);
    for (std::size_t i = 0; i < semantics.size(); ++i)
        semantics[i] = static_cast<std::uint8_t>(i * 7);
    std::vector<float> flow(2 * 3 * 4 * 2);
    for (std::size_t i = 0; i < flow.size(); ++i)
        flow[i] = 0.25F * static_cast<float>(i) - 3.0F;
    return {{"semantics", NpyArray::from<std::uint8_t>({2, 3, 4}, semantics)},
            {"flow", NpyArray::from<float>({2, 3, 4, 2}, flow)}};
}

class NpzRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(NpzRoundTrip, DecodeInvertsEncode) {
    const NpzEntries entries = sample_entries();
    const auto bytes = encode_npz(entries, GetParam());
    EXPECT_EQ(bytes, encode_npz(entries, GetParam())) << "deterministic";
    const auto arrays = decode_npz(bytes);
    ASSERT_EQ(arrays.size(), 2U);
    for (const auto& [name, array] : entries) {
        ASSERT_TRUE(arrays.contains(name));
        EXPECT_EQ(arrays.at(name).descr, array.descr);
        EXPECT_EQ(arrays.at(name).shape, array.shape);
        EXPECT_EQ(arrays.at(name).data, array.data);
    }
}

INSTANTIATE_TEST_SUITE_P(StoredAndDeflated, NpzRoundTrip, ::testing::Values(0, 1, 6, 9));

TEST(Npz, CorruptionIsDetected) {
    test::TempDir dir;
    auto bytes = encode_npz(sample_entries(), /*level=*/0);
    bytes[120] ^= 0x5A;  // inside the first member's data
    write_file_atomic(dir / "bad.npz", bytes);
    try {
        (void)read_npz(dir / "bad.npz");
        FAIL() << "expected an error";
    } catch (const InputError& error) {
        EXPECT_THAT(error.what(), HasSubstr("bad.npz: CRC mismatch in member semantics.npy"));
    }
    bytes = encode_npz(sample_entries(), 6);
    bytes.resize(bytes.size() - 30);
    write_file_atomic(dir / "short.npz", bytes);
    EXPECT_THROW((void)read_npz(dir / "short.npz"), InputError);
}

TEST(Occupancy, RoundTripWithExtent) {
    test::TempDir dir;
    core::GridSpec spec;
    spec.min_m = {-4.0, -2.0, -1.0};
    spec.max_m = {4.0, 2.0, 1.4};
    core::OccupancyGrid grid = core::OccupancyGrid::empty(spec);
    ASSERT_EQ(grid.dims, (std::array<std::size_t, 3>{20, 10, 6}));
    grid.semantics[grid.index(3, 4, 5)] = 1;
    grid.semantics[grid.index(0, 0, 0)] = core::kOccUnknownClass;
    grid.mask_camera[grid.index(3, 4, 5)] = 1;
    grid.flow[2 * grid.index(3, 4, 5) + 1] = -2.5F;
    write_occupancy(dir / "000000.npz", grid);
    const core::OccupancyGrid back = read_occupancy(dir / "000000.npz");
    EXPECT_EQ(back.dims, grid.dims);
    EXPECT_EQ(back.spec.max_m, spec.max_m);
    EXPECT_EQ(back.semantics, grid.semantics);
    EXPECT_EQ(back.mask_camera, grid.mask_camera);
    EXPECT_EQ(back.flow, grid.flow);
}

TEST(Occupancy, RejectsBadArrays) {
    test::TempDir dir;
    write_npz(dir / "a.npz",
              {{"semantics", NpyArray::from<std::uint8_t>({2}, std::vector<std::uint8_t>{0, 1})}});
    EXPECT_THAT([&] { (void)read_occupancy(dir / "a.npz"); },
                ::testing::ThrowsMessage<InputError>(
                    HasSubstr("a.npz: array 'semantics' has shape (2), expected (200, 200, 16)")));
    core::OccupancyGrid grid = core::OccupancyGrid::empty(core::GridSpec{});
    grid.semantics[5] = 77;
    write_occupancy(dir / "b.npz", grid);
    EXPECT_THAT(
        [&] { (void)read_occupancy(dir / "b.npz"); },
        ::testing::ThrowsMessage<InputError>(HasSubstr("semantics[5] = 77 is not a class id")));
}

// The independent reader: numpy itself, through Debian's python3-numpy (scripts/setup.sh installs
// it). Where it is absent the test says so and skips; the byte-level header test above still runs.
bool numpy_available() {
    return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

int run_python(const std::filesystem::path& script_path, const std::string& script) {
    std::ofstream(script_path) << script;
    const int status = std::system(("/usr/bin/python3 " + script_path.string()).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(NpzWithNumpy, NumpyReadsOurOccupancy) {
    if (!numpy_available())
        GTEST_SKIP() << "python3-numpy not installed: the numpy cross-check is skipped";
    test::TempDir dir;
    core::OccupancyGrid grid = core::OccupancyGrid::empty(core::GridSpec{});
    grid.semantics[grid.index(199, 3, 15)] = 18;  // road
    grid.mask_lidar[grid.index(1, 2, 3)] = 1;
    grid.flow[2 * grid.index(10, 20, 5)] = 1.25F;
    write_occupancy(dir / "occ.npz", grid);
    const std::string script =
        "import numpy as np\n"
        "d = np.load('" +
        (dir / "occ.npz").string() +
        "')\n"
        "assert d['semantics'].shape == (200, 200, 16) and d['semantics'].dtype == np.uint8\n"
        "assert d['semantics'][199, 3, 15] == 18 and d['semantics'].sum() == 18\n"
        "assert d['mask_lidar'][1, 2, 3] == 1 and d['mask_camera'].sum() == 0\n"
        "assert d['flow'].shape == (200, 200, 16, 2) and d['flow'].dtype == np.float32\n"
        "assert d['flow'][10, 20, 5, 0] == 1.25 and d['flow'][10, 20, 5, 1] == 0\n"
        "assert abs(d['voxel_m'][0] - 0.4) < 1e-12 and list(d['grid_max_m']) == [40, 40, 5.4]\n";
    EXPECT_EQ(run_python(dir / "check.py", script), 0);
}

TEST(NpzWithNumpy, WeReadNumpysFiles) {
    if (!numpy_available())
        GTEST_SKIP() << "python3-numpy not installed: the numpy cross-check is skipped";
    test::TempDir dir;
    // savez writes zip64 local headers (force_zip64); savez_compressed deflates.
    const std::string script =
        "import numpy as np\n"
        "a = np.arange(24, dtype=np.uint8).reshape(2, 3, 4)\n"
        "f = (np.arange(48, dtype=np.float32) * 0.5).reshape(2, 3, 4, 2)\n"
        "np.savez('" +
        (dir / "stored.npz").string() +
        "', semantics=a, flow=f)\n"
        "np.savez_compressed('" +
        (dir / "deflated.npz").string() + "', semantics=a, flow=f)\n";
    ASSERT_EQ(run_python(dir / "make.py", script), 0);
    for (const char* name : {"stored.npz", "deflated.npz"}) {
        const auto arrays = read_npz(dir / name);
        ASSERT_TRUE(arrays.contains("semantics")) << name;
        EXPECT_EQ(arrays.at("semantics").shape, (std::vector<std::size_t>{2, 3, 4}));
        const auto semantics = arrays.at("semantics").as<std::uint8_t>();
        EXPECT_EQ(semantics[23], 23);
        const auto flow = arrays.at("flow").as<float>();
        ASSERT_EQ(flow.size(), 48U);
        EXPECT_EQ(flow[47], 23.5F);
    }
}

}  // namespace
}  // namespace zopp::io
