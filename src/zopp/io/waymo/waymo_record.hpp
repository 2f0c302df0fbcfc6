// SPDX-License-Identifier: MIT
// The pieces every file of the Waymo converter shares: where a record is (for error lines), the
// sensor names of dataset.proto, and a checked 4x4 transform.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>

#include "zopp/core/se3.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/waymo/waymo_frame.pb.h"

namespace zopp::io::waymo::detail {

namespace wire = zopp::waymo_wire;

class RecordContext {
  public:
    RecordContext(std::filesystem::path file, std::size_t record)
        : file_(std::move(file)), record_(record) {}
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(file_, "record " + std::to_string(record_) + ": " + problem);
    }
    [[nodiscard]] std::size_t record() const { return record_; }

  private:
    std::filesystem::path file_;
    std::size_t record_;
};

/// CameraName.Name and LaserName.Name of dataset.proto ("CAMERA_<id>" / "LASER_<id>" otherwise).
[[nodiscard]] std::string camera_name(int id);
[[nodiscard]] std::string laser_name(int id);

/// A 4x4 row-major matrix as a rigid transform; fails naming field when it is not one.
[[nodiscard]] core::SE3 read_transform(const RecordContext& where,
                                       const wire::Matrix4& matrix,
                                       const std::string& field);

}  // namespace zopp::io::waymo::detail
