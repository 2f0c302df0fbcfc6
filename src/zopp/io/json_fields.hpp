// SPDX-License-Identifier: MIT
// Strict JSON reading. A JsonField knows its file and its place in the document, so every
// complaint names both: "run/boxes.json: tracks[3].boxes[0].size: expected 3 numbers, got 2".
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "zopp/core/se3.hpp"

namespace zopp::io {

using Json = nlohmann::json;

/// Parses a JSON file. If expected_format is not empty, the document must be an object whose
/// "format" is that string ("zopp-sequence/1"). Throws InputError otherwise.
[[nodiscard]] Json load_json_file(const std::filesystem::path& path,
                                  std::string_view expected_format);

/// The canonical text of a document, for people and for diffs: keys sorted, shortest numbers
/// that read back to the same double, any value that fits within 100 columns on one line (a
/// matrix row, a box), larger ones broken over lines with a 2-space indent, trailing newline.
/// Deterministic, so rewriting a document read from disk gives the same bytes.
[[nodiscard]] std::string dump_json(const Json& document);

/// dump_json() written atomically.
void write_json_atomic(const std::filesystem::path& path, const Json& document);

/// A number for a message: up to 10 significant digits, no trailing zeros ("320", "0.25").
[[nodiscard]] std::string number_text(double value);

/// A 4x4 matrix as nested row-major lists, the transform format of docs/formats.md.
[[nodiscard]] Json matrix_to_json(const Eigen::Matrix4d& matrix);

class JsonField {
  public:
    JsonField(std::filesystem::path file, const Json& node, std::string where)
        : file_(std::move(file)), node_(&node), where_(std::move(where)) {}

    /// A required member of this object.
    [[nodiscard]] JsonField operator[](std::string_view key) const;
    /// A member that may be absent (or null).
    [[nodiscard]] std::optional<JsonField> optional(std::string_view key) const;
    /// Element i of this array.
    [[nodiscard]] JsonField at(std::size_t index) const;
    /// Number of elements of this array (fails if it is not an array).
    [[nodiscard]] std::size_t array_size() const;

    [[nodiscard]] double number() const;  ///< finite
    [[nodiscard]] double number_at_least(double minimum, bool strict) const;
    [[nodiscard]] std::uint64_t unsigned_integer(std::uint64_t maximum = UINT64_MAX) const;
    [[nodiscard]] std::string string() const;
    [[nodiscard]] std::string nonempty_string() const;
    [[nodiscard]] bool boolean() const;
    [[nodiscard]] std::vector<double> numbers(std::size_t expected_count) const;
    [[nodiscard]] Eigen::Vector3d vector3() const { return vector<3>(); }
    [[nodiscard]] Eigen::Matrix4d matrix4() const;
    /// A 4x4 rigid transform (checked with core::check_rigid).
    [[nodiscard]] core::SE3 transform() const;
    /// A 4x4 transform whose rotation may be off by up to tolerance (|R^T R - I|, hand-written
    /// or few-digit calibrations), snapped to the nearest rotation; refused beyond it.
    [[nodiscard]] core::SE3 transform_snapped(double tolerance) const;

    [[nodiscard]] const Json& json() const { return *node_; }
    [[nodiscard]] const std::string& where() const { return where_; }
    [[nodiscard]] const std::filesystem::path& file() const { return file_; }

    /// Throws InputError "FILE: WHERE: problem".
    [[noreturn]] void fail(const std::string& problem) const;

  private:
    template <int N>
    [[nodiscard]] Eigen::Matrix<double, N, 1> vector() const {
        const std::vector<double> values = numbers(N);
        return Eigen::Map<const Eigen::Matrix<double, N, 1>>(values.data());
    }
    void expect_object() const;

    std::filesystem::path file_;
    const Json* node_;
    std::string where_;
};

/// The root of a document, for reading with JsonField.
[[nodiscard]] inline JsonField root_field(const std::filesystem::path& file, const Json& root) {
    return {file, root, ""};
}

}  // namespace zopp::io
