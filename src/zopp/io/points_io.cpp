// SPDX-License-Identifier: MIT
#include "zopp/io/points_io.hpp"

#include <cstring>
#include <string>

#include "zopp/core/taxonomy.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io {

std::vector<core::PointLabel> read_point_labels(const std::filesystem::path& path,
                                                std::optional<std::size_t> expected_points) {
    const std::size_t size = file_size_bytes(path);
    constexpr std::size_t kRecord = sizeof(core::PointLabel);
    if (size % kRecord != 0) {
        throw InputError(path, "size " + std::to_string(size) +
                                   " bytes is not a multiple of the 8-byte label record "
                                   "(uint16 class, uint16 reserved, uint32 instance): truncated?");
    }
    std::vector<core::PointLabel> labels(size / kRecord);
    read_file_into(path, size, reinterpret_cast<std::uint8_t*>(labels.data()));
    if (expected_points && labels.size() != *expected_points) {
        throw InputError(path, "has labels for " + std::to_string(labels.size()) +
                                   " points, the frame has " + std::to_string(*expected_points));
    }
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i].class_id >= core::kNumClasses) {
            throw InputError(path, "point " + std::to_string(i) + " has class id " +
                                       std::to_string(labels[i].class_id) + " (valid: 0.." +
                                       std::to_string(core::kNumClasses - 1) + ")");
        }
    }
    return labels;
}

void write_point_labels(const std::filesystem::path& path,
                        const std::vector<core::PointLabel>& labels) {
    write_file_atomic(path, std::span(reinterpret_cast<const std::uint8_t*>(labels.data()),
                                      labels.size() * sizeof(core::PointLabel)));
}

}  // namespace zopp::io
