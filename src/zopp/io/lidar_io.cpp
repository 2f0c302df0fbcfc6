// SPDX-License-Identifier: MIT
#include "zopp/io/lidar_io.hpp"

#include <bit>
#include <cstring>
#include <string>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io {

static_assert(std::endian::native == std::endian::little,
              "zopp's binary formats are little-endian; a big-endian port needs byte swaps here");

std::size_t lidar_file_points(const std::filesystem::path& path) {
    const std::size_t size = file_size_bytes(path);
    constexpr std::size_t kRecord = sizeof(core::PointXYZI);
    if (size % kRecord != 0) {
        throw InputError(path, "size " + std::to_string(size) +
                                   " bytes is not a multiple of the 16-byte point record "
                                   "(float32 x, y, z, intensity): truncated?");
    }
    if (size == 0) throw InputError(path, "empty point cloud (0 points)");
    return size / kRecord;
}

core::PointCloud read_lidar_file(const std::filesystem::path& path, bool allow_non_finite) {
    const std::size_t count = lidar_file_points(path);
    const std::size_t size = count * sizeof(core::PointXYZI);
    core::PointCloud cloud;
    cloud.points.resize(count);
    read_file_into(path, size, reinterpret_cast<std::uint8_t*>(cloud.points.data()));
    const std::size_t bad = core::first_non_finite(cloud.points);
    if (!allow_non_finite && bad != cloud.size()) {
        throw InputError(path, "point " + std::to_string(bad) + " is not finite (NaN or inf)");
    }
    return cloud;
}

void write_lidar_file(const std::filesystem::path& path, const core::PointCloud& cloud) {
    write_file_atomic(path, std::span(reinterpret_cast<const std::uint8_t*>(cloud.points.data()),
                                      cloud.points.size() * sizeof(core::PointXYZI)));
}

}  // namespace zopp::io
