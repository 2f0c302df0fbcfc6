// SPDX-License-Identifier: MIT
#include "zopp/io/pointcloud/pcd.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io::pointcloud {
namespace {

struct Field {
    std::string name;
    std::size_t size = 4;
    char type = 'F';
    std::size_t count = 1;
    Scalar scalar = Scalar::kF32;
    std::size_t offset = 0;  // bytes from the start of a point record (binary)
};

std::optional<Scalar> scalar_of(char type, std::size_t size) {
    if (type == 'F' && size == 4) return Scalar::kF32;
    if (type == 'F' && size == 8) return Scalar::kF64;
    if (type == 'I' && size == 1) return Scalar::kI8;
    if (type == 'I' && size == 2) return Scalar::kI16;
    if (type == 'I' && size == 4) return Scalar::kI32;
    if (type == 'I' && size == 8) return Scalar::kI64;
    if (type == 'U' && size == 1) return Scalar::kU8;
    if (type == 'U' && size == 2) return Scalar::kU16;
    if (type == 'U' && size == 4) return Scalar::kU32;
    if (type == 'U' && size == 8) return Scalar::kU64;
    return std::nullopt;
}

// a * b, or an InputError naming what overflowed: every size below comes from the header, and a
// product that wraps would pass the checks against the file's size and then read past it.
std::size_t checked_product(const std::filesystem::path& path,
                            std::size_t a,
                            std::size_t b,
                            const std::string& what) {
    std::size_t product = 0;
    if (__builtin_mul_overflow(a, b, &product)) {
        throw InputError(path, "PCD header: " + what + " overflows (" + std::to_string(a) + " x " +
                                   std::to_string(b) + ")");
    }
    return product;
}

std::uint32_t read_u32_le(const std::uint8_t* bytes) {
    return static_cast<std::uint32_t>(decode_scalar(Scalar::kU32, bytes, /*big_endian=*/false));
}

}  // namespace

std::vector<std::uint8_t> lzf_decompress(const std::filesystem::path& path,
                                         const std::uint8_t* input,
                                         std::size_t input_size,
                                         std::size_t output_size) {
    // A stream of runs, each led by a control byte c: c < 32 is a literal run of c + 1 bytes;
    // otherwise a back reference of length (c >> 5) + 2 (a length field of 7 continues in the
    // next byte) at distance ((c & 31) << 8 | next byte) + 1 behind the output so far.
    // A run makes at most 264 bytes from 3 (a long back reference): a larger declared size is
    // refused before it is allocated.
    constexpr std::size_t kMaxExpansion = 88;
    if (output_size / kMaxExpansion > input_size) {
        throw InputError(path, "binary_compressed data: " + std::to_string(input_size) +
                                   " bytes cannot decode to the " + std::to_string(output_size) +
                                   " the header says");
    }
    std::vector<std::uint8_t> out(output_size);
    std::size_t in = 0;
    std::size_t op = 0;
    const auto corrupt = [&path]() {
        return InputError(path, "binary_compressed data is corrupt (bad LZF stream)");
    };
    while (in < input_size) {
        const std::size_t control = input[in++];
        if (control < 32) {
            const std::size_t length = control + 1;
            if (input_size - in < length || output_size - op < length) throw corrupt();
            std::memcpy(out.data() + op, input + in, length);
            in += length;
            op += length;
            continue;
        }
        std::size_t length = control >> 5;
        if (length == 7) {
            if (in == input_size) throw corrupt();
            length += input[in++];
        }
        if (in == input_size) throw corrupt();
        const std::size_t distance = ((control & 31U) << 8) + input[in++] + 1;
        length += 2;
        if (distance > op || output_size - op < length) throw corrupt();
        // Byte by byte: the reference may overlap what it writes (a repeated pattern).
        for (std::size_t k = 0; k < length; ++k, ++op)
            out[op] = out[op - distance];
    }
    if (op != output_size) {
        throw InputError(path, "binary_compressed data decodes to " + std::to_string(op) +
                                   " bytes, the header says " + std::to_string(output_size));
    }
    return out;
}

namespace {

// The file's lines, one at a time, counted for error messages.
class Lines {
  public:
    Lines(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes)
        : path_(path), bytes_(bytes) {}

    std::optional<std::string> next() {
        if (offset_ >= bytes_.size()) return std::nullopt;
        const std::size_t start = offset_;
        while (offset_ < bytes_.size() && bytes_[offset_] != '\n')
            ++offset_;
        std::string line(bytes_.begin() + static_cast<std::ptrdiff_t>(start),
                         bytes_.begin() + static_cast<std::ptrdiff_t>(offset_));
        if (offset_ < bytes_.size()) ++offset_;  // the newline
        ++line_number_;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
    }
    [[nodiscard]] InputError header_error(const std::string& problem) const {
        return InputError(path_, "header line " + std::to_string(line_number_) + ": " + problem);
    }
    [[nodiscard]] std::size_t line_number() const { return line_number_; }
    [[nodiscard]] std::size_t offset() const { return offset_; }

  private:
    const std::filesystem::path& path_;
    const std::vector<std::uint8_t>& bytes_;
    std::size_t offset_ = 0;
    std::size_t line_number_ = 0;
};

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

std::vector<std::size_t> counts_of(std::istringstream& words,
                                   const std::string& key,
                                   const Lines& lines) {
    std::vector<std::size_t> values;
    std::string token;
    while (words >> token) {
        char* end = nullptr;
        const long long v = std::strtoll(token.c_str(), &end, 10);
        if (end != token.c_str() + token.size() || v < 0)
            throw lines.header_error(key + ": \"" + token + "\" is not a count");
        values.push_back(static_cast<std::size_t>(v));
    }
    return values;
}

// One header line's key and values into the header.
void parse_header_line(const std::string& key,
                       std::istringstream& words,
                       const Lines& lines,
                       Header& h) {
    if (key == "VERSION" || key == "VIEWPOINT") return;
    if (key == "FIELDS") {
        std::string name;
        while (words >> name)
            h.fields.push_back({name});
    } else if (key == "SIZE") {
        h.sizes = counts_of(words, key, lines);
    } else if (key == "TYPE") {
        std::string t;
        while (words >> t) {
            if (t.size() != 1) throw lines.header_error("TYPE: \"" + t + "\" is not I, U or F");
            h.types.push_back(t[0]);
        }
    } else if (key == "COUNT") {
        h.counts = counts_of(words, key, lines);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
        const std::vector<std::size_t> v = counts_of(words, key, lines);
        if (v.size() != 1) throw lines.header_error(key + ": expected one number");
        if (key == "WIDTH") h.width = v[0];
        if (key == "HEIGHT") h.height = v[0];
        if (key == "POINTS") h.points = v[0];
    } else if (key == "DATA") {
        words >> h.data_kind;
        if (h.data_kind.empty()) throw lines.header_error("DATA without a kind");
    } else {
        throw lines.header_error("unknown key \"" + key + "\"");
    }
}

// The header, up to and including its DATA line; the field lists checked against each other.
Header parse_header(const std::filesystem::path& path, Lines& lines) {
    Header h;
    while (h.data_kind.empty()) {
        const std::optional<std::string> line = lines.next();
        if (!line) throw InputError(path, "PCD header has no DATA line");
        std::istringstream words(*line);
        std::string key;
        if (!(words >> key) || key[0] == '#') continue;
        parse_header_line(key, words, lines, h);
    }
    if (h.fields.empty()) throw InputError(path, "PCD header has no FIELDS");
    if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);  // COUNT is optional
    if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
        h.counts.size() != h.fields.size()) {
        throw InputError(path, "PCD header: FIELDS, SIZE, TYPE and COUNT differ in length (" +
                                   std::to_string(h.fields.size()) + ", " +
                                   std::to_string(h.sizes.size()) + ", " +
                                   std::to_string(h.types.size()) + ", " +
                                   std::to_string(h.counts.size()) + ")");
    }
    if (!h.width) throw InputError(path, "PCD header has no WIDTH");
    return h;
}

// The point records: every field's type and offset, the record size, the point count, and
// which fields are x, y, z and the intensity (-1: none).
struct Layout {
    std::vector<Field> fields;
    std::size_t record = 0;
    std::size_t n = 0;
    std::array<int, 4> xyzi{-1, -1, -1, -1};
};

Layout lay_out(const std::filesystem::path& path, Header& h) {
    Layout l;
    const std::size_t grid = checked_product(path, *h.width, h.height, "WIDTH x HEIGHT");
    l.n = h.points.value_or(grid);
    if (l.n != grid) {
        throw InputError(path, "PCD header: POINTS " + std::to_string(l.n) +
                                   " is not WIDTH x HEIGHT " + std::to_string(grid));
    }
    l.fields = std::move(h.fields);
    for (std::size_t f = 0; f < l.fields.size(); ++f) {
        Field& field = l.fields[f];
        field.size = h.sizes[f];
        field.type = h.types[f];
        field.count = h.counts[f];
        const std::optional<Scalar> scalar = scalar_of(field.type, field.size);
        if (!scalar) {
            throw InputError(path, "PCD field " + field.name + ": no type " +
                                       std::string(1, field.type) + " of size " +
                                       std::to_string(field.size));
        }
        field.scalar = *scalar;
        field.offset = l.record;
        l.record +=
            checked_product(path, field.size, field.count, "field " + field.name + " SIZE x COUNT");
        if (l.record < field.offset) throw InputError(path, "PCD header: the point record overflows");
        const int slot = field.name == "x"                                ? 0
                         : field.name == "y"                              ? 1
                         : field.name == "z"                              ? 2
                         : is_intensity_name(field.name) && l.xyzi[3] < 0 ? 3
                                                                          : -1;
        if (slot < 0) continue;
        if (field.count != 1) {
            throw InputError(path, "PCD field " + field.name + " has COUNT " +
                                       std::to_string(field.count) + ", expected 1");
        }
        l.xyzi[static_cast<std::size_t>(slot)] = static_cast<int>(f);
    }
    if (l.xyzi[0] < 0 || l.xyzi[1] < 0 || l.xyzi[2] < 0)
        throw InputError(path, "PCD has no x, y and z fields");
    return l;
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
    Header header = parse_header(path, lines);
    const Layout layout = lay_out(path, header);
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
