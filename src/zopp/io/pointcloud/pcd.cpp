// SPDX-License-Identifier: MIT
#include "zopp/io/pointcloud/pcd.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/pointcloud/pcd_header.hpp"

namespace zopp::io::pointcloud {
namespace {

using detail::checked_product;
using detail::Field;
using detail::Header;
using detail::Layout;
using detail::Lines;

std::uint32_t read_u32_le(const std::uint8_t* bytes) {
    return static_cast<std::uint32_t>(decode_scalar(Scalar::kU32, bytes, /*big_endian=*/false));
}

// One ascii point line's x, y, z and intensity.
std::array<double, 4> ascii_point(const std::filesystem::path& path,
                                  const Layout& l,
                                  const std::string& line,
                                  std::size_t p,
                                  std::size_t line_number) {
    std::istringstream words(line);
    std::array<double, 4> values{0.0, 0.0, 0.0, 0.0};
    const auto where = [&] {
        return "point " + std::to_string(p) + " (line " + std::to_string(line_number) + "): ";
    };
    for (std::size_t f = 0; f < l.fields.size(); ++f) {
        for (std::size_t c = 0; c < l.fields[f].count; ++c) {
            std::string token;
            if (!(words >> token))
                throw InputError(path, where() + "expected a value for every field");
            // strtod reads "nan" and "inf", PCL's spelling of a missing return.
            char* end = nullptr;
            const double v = std::strtod(token.c_str(), &end);
            if (end != token.c_str() + token.size())
                throw InputError(path, where() + "\"" + token + "\" is not a number");
            for (std::size_t slot = 0; slot < 4; ++slot) {
                if (l.xyzi[slot] == static_cast<int>(f)) values[slot] = v;
            }
        }
    }
    return values;
}

void read_ascii(const std::filesystem::path& path, const Layout& l, Lines& lines, PointFile& file) {
    for (std::size_t p = 0; p < l.n; ++p) {
        std::optional<std::string> line = lines.next();
        while (line && line->find_first_not_of(" \t") == std::string::npos)
            line = lines.next();
        if (!line) {
            throw InputError(path, "truncated: the data ends at point " + std::to_string(p) +
                                       " of " + std::to_string(l.n));
        }
        const std::array<double, 4> v = ascii_point(path, l, *line, p, lines.line_number());
        add_point(file, v[0], v[1], v[2], v[3]);
    }
}

// binary_compressed: the sizes, then the LZF stream of one array per field.
std::vector<std::uint8_t> decompress(const std::filesystem::path& path,
                                     const std::uint8_t* data,
                                     std::size_t available,
                                     std::size_t needed,
                                     std::size_t n) {
    if (available < 8) throw InputError(path, "truncated: no binary_compressed sizes");
    const std::size_t compressed = read_u32_le(data);
    const std::size_t uncompressed = read_u32_le(data + 4);
    if (available - 8 < compressed) {
        throw InputError(path, "truncated: " + std::to_string(compressed) +
                                   " compressed bytes declared, the file has " +
                                   std::to_string(available - 8));
    }
    if (uncompressed != needed) {
        throw InputError(path, "binary_compressed: " + std::to_string(uncompressed) +
                                   " bytes uncompressed, " + std::to_string(n) + " points need " +
                                   std::to_string(needed));
    }
    return lzf_decompress(path, data + 8, compressed, uncompressed);
}

// Binary data: point records (binary), or one array per field (binary_compressed, where
// grouping a field's values makes them compress better).
void read_binary(const std::filesystem::path& path,
                 const Layout& l,
                 const std::string& kind,
                 const std::vector<std::uint8_t>& bytes,
                 std::size_t offset,
                 PointFile& file) {
    std::vector<std::uint8_t> decompressed;
    const std::uint8_t* data = bytes.data() + offset;
    const std::size_t available = bytes.size() - offset;
    const std::size_t needed = checked_product(path, l.n, l.record, "POINTS x the point record");
    bool by_field = false;
    if (kind == "binary") {
        if (available < needed) {
            throw InputError(path, "truncated: " + std::to_string(l.n) + " points need " +
                                       std::to_string(needed) + " bytes of data, the file has " +
                                       std::to_string(available));
        }
    } else if (kind == "binary_compressed") {
        decompressed = decompress(path, data, available, needed, l.n);
        data = decompressed.data();
        by_field = true;
    } else {
        throw InputError(path, "unknown DATA kind \"" + kind + "\"");
    }
    for (std::size_t p = 0; p < l.n; ++p) {
        std::array<double, 4> values{0.0, 0.0, 0.0, 0.0};
        for (std::size_t slot = 0; slot < 4; ++slot) {
            if (l.xyzi[slot] < 0) continue;
            const Field& field = l.fields[static_cast<std::size_t>(l.xyzi[slot])];
            const std::size_t at = by_field ? field.offset * l.n + p * field.size * field.count
                                            : p * l.record + field.offset;
            values[slot] = decode_scalar(field.scalar, data + at, /*big_endian=*/false);
        }
        add_point(file, values[0], values[1], values[2], values[3]);
    }
}

}  // namespace

PointFile read_pcd(const std::filesystem::path& path) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    Lines lines(path, bytes);
    Header header = detail::parse_header(path, lines);
    const Layout layout = detail::lay_out(path, header);
    PointFile file;
    // Every point takes at least a byte of the file (LZF aside, whose points grow the vector): a
    // header claiming more reserves no more than the file could hold.
    file.cloud.points.reserve(std::min(layout.n, bytes.size()));
    if (header.data_kind == "ascii") {
        read_ascii(path, layout, lines, file);
    } else {
        read_binary(path, layout, header.data_kind, bytes, lines.offset(), file);
    }
    return file;
}

}  // namespace zopp::io::pointcloud