// SPDX-License-Identifier: MIT
// NumPy's .npy format (version 1.0 written; 1.x, 2.x and 3.x read): a magic string, a header
// that is a Python dict literal ({'descr', 'fortran_order', 'shape'}), then the raw C-order
// array. Written by hand because Debian ships no C++ npy/npz library.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace zopp::io {

/// dtype descriptor of a C++ element type, as numpy writes it.
template <typename T>
constexpr const char* npy_descr();
template <>
constexpr const char* npy_descr<std::uint8_t>() {
    return "|u1";
}
template <>
constexpr const char* npy_descr<std::uint16_t>() {
    return "<u2";
}
template <>
constexpr const char* npy_descr<std::uint32_t>() {
    return "<u4";
}
template <>
constexpr const char* npy_descr<std::int32_t>() {
    return "<i4";
}
template <>
constexpr const char* npy_descr<float>() {
    return "<f4";
}
template <>
constexpr const char* npy_descr<double>() {
    return "<f8";
}

/// An n-dimensional array with its dtype and shape, and its data as raw little-endian bytes.
struct NpyArray {
    std::string descr;               ///< "|u1", "<f4", ...
    std::vector<std::size_t> shape;  ///< C order
    std::vector<std::uint8_t> data;

    [[nodiscard]] std::size_t num_elements() const {
        std::size_t n = 1;
        for (const std::size_t d : shape)
            n *= d;
        return n;
    }

    template <typename T>
    [[nodiscard]] static NpyArray from(std::vector<std::size_t> shape, std::span<const T> values) {
        NpyArray array{npy_descr<T>(), std::move(shape), {}};
        if (array.num_elements() != values.size()) {
            throw std::invalid_argument("NpyArray::from: shape does not match the element count");
        }
        array.data.resize(values.size_bytes());
        std::memcpy(array.data.data(), values.data(), values.size_bytes());
        return array;
    }

    /// The elements as T. Throws std::invalid_argument if the dtype is not T's.
    template <typename T>
    [[nodiscard]] std::vector<T> as() const {
        if (descr != npy_descr<T>()) {
            throw std::invalid_argument("array has dtype " + descr + ", expected " +
                                        npy_descr<T>());
        }
        std::vector<T> values(data.size() / sizeof(T));
        std::memcpy(values.data(), data.data(), values.size() * sizeof(T));
        return values;
    }
};

/// The .npy preamble of an array: magic, version 1.0, header length and the header dict, padded
/// so that the data that follows starts on a 64-byte boundary, as numpy writes it.
[[nodiscard]] std::string npy_preamble(const NpyArray& array);

/// The .npy bytes of an array: npy_preamble() then the data.
[[nodiscard]] std::vector<std::uint8_t> encode_npy(const NpyArray& array);

/// Parses .npy bytes. Throws std::invalid_argument naming the problem (bad magic, Fortran order,
/// a data size that does not match the shape); callers add the file name.
[[nodiscard]] NpyArray decode_npy(std::span<const std::uint8_t> bytes);

/// The same, taking ownership of the bytes: the data is moved, not copied.
[[nodiscard]] NpyArray decode_npy(std::vector<std::uint8_t>&& bytes);

}  // namespace zopp::io
