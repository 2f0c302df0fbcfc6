// SPDX-License-Identifier: MIT
#include "zopp/io/pointcloud/pcd_header.hpp"

#include <cstdlib>
#include <sstream>
#include <utility>

namespace zopp::io::pointcloud::detail {
namespace {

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

std::vector<std::size_t> counts_of(std::istringstream& words,
                                   const std::string& key,
                                   const Lines& lines) {
    std::vector<std::size_t> values;
    std::string token;
    while (words >> token) {
        char* end = nullptr;
        const long long v = std::strtoll(token.c_str(), &end, 10);
        if (end != token.c_str() + token.size() || v < 0)
            throw lines.error(key + ": \"" + token + "\" is not a count");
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
            if (t.size() != 1) throw lines.error("TYPE: \"" + t + "\" is not I, U or F");
            h.types.push_back(t[0]);
        }
    } else if (key == "COUNT") {
        h.counts = counts_of(words, key, lines);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
        const std::vector<std::size_t> v = counts_of(words, key, lines);
        if (v.size() != 1) throw lines.error(key + ": expected one number");
        if (key == "WIDTH") h.width = v[0];
        if (key == "HEIGHT") h.height = v[0];
        if (key == "POINTS") h.points = v[0];
    } else if (key == "DATA") {
        words >> h.data_kind;
        if (h.data_kind.empty()) throw lines.error("DATA without a kind");
    } else {
        throw lines.error("unknown key \"" + key + "\"");
    }
}

}  // namespace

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
        if (l.record < field.offset)
            throw InputError(path, "PCD header: the point record overflows");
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

}  // namespace zopp::io::pointcloud::detail
