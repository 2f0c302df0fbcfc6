// SPDX-License-Identifier: MIT
// The TFRecord container: a file is a sequence of records, each
//   uint64 length | uint32 masked_crc32c(length bytes) | data[length] | uint32 masked_crc32c(data)
// all little-endian. Both checksums are verified: a flipped byte or a truncated file is an
// InputError naming the file and the record index.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace zopp::io::waymo {

/// Splits a whole TFRecord file's bytes into records (views into bytes). Throws InputError
/// (naming path and the 0-based record index) on truncation or a CRC mismatch.
[[nodiscard]] std::vector<std::span<const std::uint8_t>> split_tfrecords(
    const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

/// Appends one framed record to out (for writers and tests).
void append_tfrecord(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> data);

}  // namespace zopp::io::waymo
