// SPDX-License-Identifier: MIT
#include "zopp/io/npy.hpp"

#include <charconv>
#include <string_view>
#include <utility>

namespace zopp::io {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";

std::size_t element_size(const std::string& descr) {
    // descr is <byte order><kind><size>, e.g. "<f4"; '|' means byte order does not apply.
    if (descr.size() < 3 || (descr[0] != '<' && descr[0] != '|')) {
        throw std::invalid_argument("unsupported dtype '" + descr +
                                    "' (only little-endian dtypes are read)");
    }
    std::size_t size = 0;
    const auto [end, error] = std::from_chars(descr.data() + 2, descr.data() + descr.size(), size);
    if (error != std::errc() || end != descr.data() + descr.size() || size == 0) {
        throw std::invalid_argument("unsupported dtype '" + descr + "'");
    }
    // Unicode strings count characters, stored as 4-byte code points ("<U32" is 128 bytes).
    if (descr[1] == 'U') size *= 4;
    return size;
}

// The value text after 'key': in the header dict, up to (not including) the next top-level comma
// or closing brace.
std::string_view dict_value(std::string_view header, std::string_view key) {
    // Appended, not "'" + key + "'": GCC 12 at -O3 reports a false -Wrestrict on that chain.
    std::string quoted = "'";
    quoted.append(key).append("'");
    std::size_t at = header.find(quoted);
    if (at == std::string_view::npos) {
        throw std::invalid_argument("npy header has no '" + std::string(key) + "'");
    }
    at = header.find(':', at + quoted.size());
    if (at == std::string_view::npos) throw std::invalid_argument("malformed npy header");
    std::size_t begin = at + 1;
    while (begin < header.size() && header[begin] == ' ')
        ++begin;
    int depth = 0;
    std::size_t end = begin;
    for (; end < header.size(); ++end) {
        const char c = header[end];
        if (c == '(') ++depth;
        if (c == ')') --depth;
        if (depth == 0 && (c == ',' || c == '}')) break;
    }
    return header.substr(begin, end - begin);
}

std::vector<std::size_t> parse_shape(std::string_view text) {
    if (text.size() < 2 || text.front() != '(' || text.back() != ')') {
        throw std::invalid_argument("malformed npy shape '" + std::string(text) + "'");
    }
    std::vector<std::size_t> shape;
    const char* p = text.data() + 1;
    const char* end = text.data() + text.size() - 1;
    while (p < end) {
        while (p < end && (*p == ' ' || *p == ','))
            ++p;
        if (p == end) break;
        std::size_t dim = 0;
        const auto [next, error] = std::from_chars(p, end, dim);
        if (error != std::errc()) {
            throw std::invalid_argument("malformed npy shape '" + std::string(text) + "'");
        }
        shape.push_back(dim);
        p = next;
    }
    return shape;
}

}  // namespace

std::string npy_preamble(const NpyArray& array) {
    std::string shape = "(";
    for (const std::size_t d : array.shape)
        shape += std::to_string(d) + ", ";
    if (array.shape.size() > 1) shape.resize(shape.size() - 2);
    if (array.shape.size() == 1) shape.resize(shape.size() - 1);  // "(5,)"
    shape += ")";
    std::string header =
        "{'descr': '" + array.descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
    // magic (6) + version (2) + header length (2) + header, padded with spaces and ended by a
    // newline so that the data starts on a 64-byte boundary.
    const std::size_t unpadded = kMagic.size() + 2 + 2 + header.size() + 1;
    header.append((64 - unpadded % 64) % 64, ' ');
    header += '\n';
    if (header.size() > 0xFFFF) throw std::invalid_argument("npy header too long");
    std::string preamble(kMagic);
    preamble += '\x01';  // format version 1.0
    preamble += '\x00';
    preamble += static_cast<char>(header.size() & 0xFF);
    preamble += static_cast<char>(header.size() >> 8);
    return preamble + header;
}

std::vector<std::uint8_t> encode_npy(const NpyArray& array) {
    const std::string preamble = npy_preamble(array);
    std::vector<std::uint8_t> bytes(preamble.size() + array.data.size());
    std::memcpy(bytes.data(), preamble.data(), preamble.size());
    if (!array.data.empty()) {
        std::memcpy(bytes.data() + preamble.size(), array.data.data(), array.data.size());
    }
    return bytes;
}

namespace {

// Parses the preamble; returns the array without data and the offset where the data starts.
std::pair<NpyArray, std::size_t> parse_npy(std::span<const std::uint8_t> bytes) {
    if (bytes.size() < 10 ||
        std::string_view(reinterpret_cast<const char*>(bytes.data()), kMagic.size()) != kMagic) {
        throw std::invalid_argument("not a .npy array (bad magic)");
    }
    const std::uint8_t major = bytes[6];
    std::size_t header_length = 0;
    std::size_t header_start = 0;
    if (major == 1) {
        header_length = bytes[8] | (static_cast<std::size_t>(bytes[9]) << 8);
        header_start = 10;
    } else if (major == 2 || major == 3) {
        if (bytes.size() < 12) throw std::invalid_argument("truncated npy header");
        header_length = bytes[8] | (static_cast<std::size_t>(bytes[9]) << 8) |
                        (static_cast<std::size_t>(bytes[10]) << 16) |
                        (static_cast<std::size_t>(bytes[11]) << 24);
        header_start = 12;
    } else {
        throw std::invalid_argument("unsupported npy version " + std::to_string(major));
    }
    if (header_start + header_length > bytes.size()) {
        throw std::invalid_argument("truncated npy header");
    }
    const std::string_view header(reinterpret_cast<const char*>(bytes.data() + header_start),
                                  header_length);
    NpyArray array;
    const std::string_view descr = dict_value(header, "descr");
    if (descr.size() < 2 || descr.front() != '\'' || descr.back() != '\'') {
        throw std::invalid_argument("unsupported npy descr " + std::string(descr));
    }
    array.descr = std::string(descr.substr(1, descr.size() - 2));
    if (dict_value(header, "fortran_order") != "False") {
        throw std::invalid_argument("Fortran-order arrays are not supported");
    }
    array.shape = parse_shape(dict_value(header, "shape"));
    // The product is checked: a shape whose element count wraps around could match any data
    // size, and its num_elements() would then index far past the data.
    std::size_t expected = element_size(array.descr);
    for (const std::size_t dim : array.shape) {
        if (__builtin_mul_overflow(expected, dim, &expected)) {
            throw std::invalid_argument("npy shape " + std::string(dict_value(header, "shape")) +
                                        " is too large");
        }
    }
    const std::size_t available = bytes.size() - header_start - header_length;
    if (available != expected) {
        throw std::invalid_argument("npy data is " + std::to_string(available) +
                                    " bytes, its shape and dtype need " + std::to_string(expected));
    }
    return {std::move(array), header_start + header_length};
}

}  // namespace

NpyArray decode_npy(std::span<const std::uint8_t> bytes) {
    auto [array, data_start] = parse_npy(bytes);
    array.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(data_start), bytes.end());
    return array;
}

NpyArray decode_npy(std::vector<std::uint8_t>&& bytes) {
    auto [array, data_start] = parse_npy(bytes);
    bytes.erase(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(data_start));
    array.data = std::move(bytes);
    return array;
}

}  // namespace zopp::io
