// SPDX-License-Identifier: MIT
// A PCD file's header (FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS, DATA) and the point
// record layout it declares, every size checked against overflow.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zopp/io/error.hpp"
#include "zopp/io/pointcloud/point_file.hpp"
#include "zopp/io/pointcloud/text_lines.hpp"

namespace zopp::io::pointcloud::detail {

struct Field {
    std::string name;
    std::size_t size = 4;
    char type = 'F';
    std::size_t count = 1;
    Scalar scalar = Scalar::kF32;
    std::size_t offset = 0;  // bytes from the start of a point record (binary)
};

using Lines = TextLines;

struct Header {
    std::vector<Field> fields;
    std::vector<std::size_t> sizes;
    std::vector<char> types;
    std::vector<std::size_t> counts;
    std::optional<std::size_t> width;
    std::size_t height = 1;
    std::optional<std::size_t> points;
    std::string data_kind;
};

/// The header, up to and including its DATA line; the field lists checked against each other.
[[nodiscard]] Header parse_header(const std::filesystem::path& path, Lines& lines);

// The point records: every field's type and offset, the record size, the point count, and
// which fields are x, y, z and the intensity (-1: none).
struct Layout {
    std::vector<Field> fields;
    std::size_t record = 0;
    std::size_t n = 0;
    std::array<int, 4> xyzi{-1, -1, -1, -1};
};

/// The layout of h's records (h's fields move into it); InputError when the sizes overflow, a
/// type is unknown, or x, y or z is missing.
[[nodiscard]] Layout lay_out(const std::filesystem::path& path, Header& h);

// a * b, or an InputError naming what overflowed: every size below comes from the header, and a
// product that wraps would pass the checks against the file's size and then read past it.
[[nodiscard]] std::size_t checked_product(const std::filesystem::path& path,
                                          std::size_t a,
                                          std::size_t b,
                                          const std::string& what);

}  // namespace zopp::io::pointcloud::detail
