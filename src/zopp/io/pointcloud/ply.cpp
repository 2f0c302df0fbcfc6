// SPDX-License-Identifier: MIT
#include "zopp/io/pointcloud/ply.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/pointcloud/text_lines.hpp"

namespace zopp::io::pointcloud {
namespace {

struct Property {
    std::string name;
    Scalar type = Scalar::kF32;
    bool is_list = false;
    Scalar count_type = Scalar::kU8;  // lists: the type of the leading element count
};

struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
};

std::optional<Scalar> scalar_of(const std::string& name) {
    // Both spellings of the PLY type names are in use.
    if (name == "char" || name == "int8") return Scalar::kI8;
    if (name == "uchar" || name == "uint8") return Scalar::kU8;
    if (name == "short" || name == "int16") return Scalar::kI16;
    if (name == "ushort" || name == "uint16") return Scalar::kU16;
    if (name == "int" || name == "int32") return Scalar::kI32;
    if (name == "uint" || name == "uint32") return Scalar::kU32;
    if (name == "float" || name == "float32") return Scalar::kF32;
    if (name == "double" || name == "float64") return Scalar::kF64;
    return std::nullopt;
}

enum class Encoding { kAscii, kLittleEndian, kBigEndian };

// Reads values of the data section one at a time, ascii or binary, and says where it ran out.
class DataReader {
  public:
    DataReader(const std::filesystem::path& path,
               const std::vector<std::uint8_t>& bytes,
               std::size_t offset,
               Encoding encoding)
        : path_(path), bytes_(bytes), offset_(offset), encoding_(encoding) {}

    // The next value; nullopt if the data ends first.
    std::optional<double> next(Scalar type) {
        if (encoding_ == Encoding::kAscii) return next_token();
        const std::size_t n = scalar_bytes(type);
        if (bytes_.size() - offset_ < n) return std::nullopt;
        const double v =
            decode_scalar(type, bytes_.data() + offset_, encoding_ == Encoding::kBigEndian);
        offset_ += n;
        return v;
    }

    // Binary data only: the bytes not read yet, and skipping over bytes decoded elsewhere.
    [[nodiscard]] const std::uint8_t* position() const { return bytes_.data() + offset_; }
    [[nodiscard]] std::size_t remaining() const { return bytes_.size() - offset_; }
    void skip(std::size_t n) { offset_ += n; }

  private:
    std::optional<double> next_token() {
        while (offset_ < bytes_.size() && std::isspace(bytes_[offset_]))
            ++offset_;
        if (offset_ == bytes_.size()) return std::nullopt;
        std::size_t end = offset_;
        while (end < bytes_.size() && !std::isspace(bytes_[end]))
            ++end;
        const std::string token(bytes_.begin() + static_cast<std::ptrdiff_t>(offset_),
                                bytes_.begin() + static_cast<std::ptrdiff_t>(end));
        offset_ = end;
        char* stop = nullptr;
        const double v = std::strtod(token.c_str(), &stop);
        if (stop != token.c_str() + token.size()) {
            throw InputError(path_, "\"" + token + "\" is not a number");
        }
        return v;
    }

    const std::filesystem::path& path_;
    const std::vector<std::uint8_t>& bytes_;
    std::size_t offset_;
    Encoding encoding_;
};

using detail::TextLines;

// The next header line; the header ends only at "end_header" and its newline.
std::string header_line(const std::filesystem::path& path, TextLines& lines) {
    std::optional<std::string> line = lines.next();
    if (!line || !lines.newline_terminated())
        throw InputError(path, "PLY header has no end_header line");
    return *line;
}

struct Header {
    std::optional<Encoding> encoding;
    std::vector<Element> elements;
    std::size_t data_offset = 0;  // the first byte after end_header
};

Encoding encoding_of(std::istringstream& words, const TextLines& lines) {
    std::string name;
    std::string version;
    words >> name >> version;
    Encoding encoding = Encoding::kAscii;
    if (name == "ascii") {
        encoding = Encoding::kAscii;
    } else if (name == "binary_little_endian") {
        encoding = Encoding::kLittleEndian;
    } else if (name == "binary_big_endian") {
        encoding = Encoding::kBigEndian;
    } else {
        throw lines.error("unknown format \"" + name + "\"");
    }
    if (version != "1.0") throw lines.error("unknown version \"" + version + "\"");
    return encoding;
}

Property property_of(std::istringstream& words, const TextLines& lines) {
    Property property;
    std::string type;
    words >> type;
    if (type == "list") {
        std::string count_type;
        property.is_list = true;
        words >> count_type >> type;
        const std::optional<Scalar> c = scalar_of(count_type);
        if (!c) throw lines.error("unknown list count type \"" + count_type + "\"");
        property.count_type = *c;
    }
    const std::optional<Scalar> t = scalar_of(type);
    if (!t) throw lines.error("unknown property type \"" + type + "\"");
    property.type = *t;
    if (!(words >> property.name)) throw lines.error("property without a name");
    return property;
}

// The header: "ply", then format, element and property lines up to "end_header".
Header read_header(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
    TextLines lines(path, bytes);
    if (bytes.size() < 4 || header_line(path, lines) != "ply")
        throw InputError(path, "not a PLY file");
    Header h;
    while (true) {
        std::istringstream words(header_line(path, lines));
        std::string keyword;
        if (!(words >> keyword) || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "end_header") break;
        if (keyword == "format") {
            h.encoding = encoding_of(words, lines);
        } else if (keyword == "element") {
            Element element;
            long long count = -1;
            if (!(words >> element.name >> count) || count < 0) {
                throw lines.error("expected \"element NAME COUNT\"");
            }
            element.count = static_cast<std::size_t>(count);
            h.elements.push_back(element);
        } else if (keyword == "property") {
            if (h.elements.empty()) throw lines.error("property before any element");
            h.elements.back().properties.push_back(property_of(words, lines));
        } else {
            throw lines.error("unknown keyword \"" + keyword + "\"");
        }
    }
    if (!h.encoding) throw InputError(path, "PLY header has no format line");
    h.data_offset = lines.offset();
    return h;
}

using Slots = std::array<int, 4>;  // which property is x, y, z, intensity (-1: absent)

Slots vertex_slots(const std::filesystem::path& path, const Element& element) {
    Slots xyzi{-1, -1, -1, -1};
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& property = element.properties[p];
        const int slot = property.name == "x"                              ? 0
                         : property.name == "y"                            ? 1
                         : property.name == "z"                            ? 2
                         : is_intensity_name(property.name) && xyzi[3] < 0 ? 3
                                                                           : -1;
        if (slot < 0) continue;
        if (property.is_list) {
            throw InputError(path, "vertex property " + property.name + " is a list");
        }
        xyzi[static_cast<std::size_t>(slot)] = static_cast<int>(p);
    }
    if (xyzi[0] < 0 || xyzi[1] < 0 || xyzi[2] < 0) {
        throw InputError(path, "the vertex element has no x, y and z properties");
    }
    return xyzi;
}

// Binary vertices without lists are fixed-size records: decoded in place, at the speed of the
// PCD reader (the value-by-value path of read_rows is 3-4x slower).
void read_fixed_vertices(const std::filesystem::path& path,
                         const Element& element,
                         const Slots& xyzi,
                         bool big,
                         DataReader& data,
                         PointFile& file) {
    std::vector<std::size_t> offsets;
    std::size_t record = 0;
    for (const Property& property : element.properties) {
        offsets.push_back(record);
        record += scalar_bytes(property.type);
    }
    if (data.remaining() / record < element.count) {
        throw InputError(path, "truncated: the data ends in vertex " +
                                   std::to_string(data.remaining() / record) + " of " +
                                   std::to_string(element.count));
    }
    const std::uint8_t* at = data.position();
    for (std::size_t row = 0; row < element.count; ++row, at += record) {
        double values[4] = {0.0, 0.0, 0.0, 0.0};
        for (std::size_t slot = 0; slot < 4; ++slot) {
            if (xyzi[slot] < 0) continue;
            const auto p = static_cast<std::size_t>(xyzi[slot]);
            values[slot] = decode_scalar(element.properties[p].type, at + offsets[p], big);
        }
        add_point(file, values[0], values[1], values[2], values[3]);
    }
    data.skip(element.count * record);
}

// An element's rows value by value (ascii, or with lists); the vertices' points into file.
void read_rows(const std::filesystem::path& path,
               const Element& element,
               const Slots& xyzi,
               bool vertex,
               DataReader& data,
               PointFile& file) {
    // An element without properties holds no data, whatever its count (a loop over 2^60
    // empty rows would never end).
    const std::size_t rows = element.properties.empty() ? 0 : element.count;
    for (std::size_t row = 0; row < rows; ++row) {
        double values[4] = {0.0, 0.0, 0.0, 0.0};
        for (std::size_t p = 0; p < element.properties.size(); ++p) {
            const Property& property = element.properties[p];
            const auto value = [&](Scalar type) {
                const std::optional<double> v = data.next(type);
                if (!v) {
                    throw InputError(path, "truncated: the data ends in " + element.name + " " +
                                               std::to_string(row) + " of " +
                                               std::to_string(element.count));
                }
                return *v;
            };
            if (property.is_list) {
                const double n = value(property.count_type);
                if (!(n >= 0.0)) throw InputError(path, "negative list length");
                // Each entry takes at least a byte: a longer list runs past the data (and a
                // float count beyond size_t would not even convert).
                if (n > static_cast<double>(data.remaining())) {
                    throw InputError(path, "truncated: a list of " + element.name + " " +
                                               std::to_string(row) + " runs past the data");
                }
                for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
                    (void)value(property.type);
                continue;
            }
            const double v = value(property.type);
            for (std::size_t slot = 0; slot < 4; ++slot) {
                if (xyzi[slot] == static_cast<int>(p)) values[slot] = v;
            }
        }
        if (vertex) add_point(file, values[0], values[1], values[2], values[3]);
    }
}

}  // namespace

PointFile read_ply(const std::filesystem::path& path) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    const Header header = read_header(path, bytes);
    DataReader data(path, bytes, header.data_offset, *header.encoding);
    PointFile file;
    for (const Element& element : header.elements) {
        const bool vertex = element.name == "vertex";
        Slots xyzi{-1, -1, -1, -1};
        if (vertex) {
            xyzi = vertex_slots(path, element);
            // No more than the file could hold: a header claiming 2^60 vertices is refused by
            // the data check, not by an allocation.
            file.cloud.points.reserve(std::min(element.count, data.remaining()));
            const bool fixed = std::none_of(element.properties.begin(), element.properties.end(),
                                            [](const Property& p) { return p.is_list; });
            if (fixed && *header.encoding != Encoding::kAscii) {
                read_fixed_vertices(path, element, xyzi, *header.encoding == Encoding::kBigEndian,
                                    data, file);
                return file;
            }
        }
        read_rows(path, element, xyzi, vertex, data, file);
        if (vertex) return file;  // the elements after the vertices (faces, ...) are not needed
    }
    throw InputError(path, "no vertex element");
}

}  // namespace zopp::io::pointcloud
