// SPDX-License-Identifier: MIT
// Point files of other tools, by extension (ZOPP_FUZZ_EXTENSION: ".pcd", ".ply" or ".bin"):
// read_point_file, and for .pcd the LZF decoder on its own, for .bin also the KITTI Velodyne and
// zopp LiDAR readers (the same 16-byte records).
#include <cstring>

#include "fuzz_support.hpp"
#include "zopp/io/kitti/kitti_format.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/pointcloud/pcd.hpp"
#include "zopp/io/pointcloud/point_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::string extension = ZOPP_FUZZ_EXTENSION;
    const std::filesystem::path file = fuzz::scratch() / ("points" + extension);
    fuzz::write_input(file, {data, size});
    fuzz::expect_input_error([&] { (void)io::pointcloud::read_point_file(file); });
    if (extension == ".pcd" && size >= 4) {
        // LZF alone: a declared output size (first 4 bytes, at most 16 MiB) and a payload.
        std::uint32_t declared = 0;
        std::memcpy(&declared, data, 4);
        fuzz::expect_input_error([&] {
            (void)io::pointcloud::lzf_decompress(file, data + 4, size - 4, declared % (1U << 24));
        });
    }
#if ZOPP_FUZZ_BIN
    if (extension == ".bin") {
        fuzz::expect_input_error([&] { (void)io::kitti::read_velodyne(file); });
        fuzz::expect_input_error([&] { (void)io::read_lidar_file(file); });
        fuzz::expect_input_error([&] { (void)io::read_lidar_file(file, true); });
    }
#endif
    return 0;
}
