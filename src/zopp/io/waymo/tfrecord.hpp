// SPDX-License-Identifier: MIT
// The TFRecord container: a file is a sequence of records, each
//   uint64 length | uint32 masked_crc32c(length bytes) | data[length] | uint32 masked_crc32c(data)
// all little-endian. Both checksums are verified: a flipped byte or a truncated file is an
// InputError naming the file and the record index.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <vector>

namespace zopp::io::waymo {

/// Splits a whole TFRecord file's bytes into records (views into bytes). Throws InputError
/// (naming path and the 0-based record index) on truncation or a CRC mismatch.
[[nodiscard]] std::vector<std::span<const std::uint8_t>> split_tfrecords(
    const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

/// Reads a TFRecord file one record at a time (a Waymo segment is about 1 GB: it is never held
/// in memory whole). The same checks and messages as split_tfrecords().
class TfRecordReader {
  public:
    /// Throws InputError if the file cannot be opened.
    explicit TfRecordReader(std::filesystem::path path);
    /// Reads the next record into data; false at the end of the file.
    [[nodiscard]] bool next(std::vector<std::uint8_t>& data);
    /// The number of records read so far.
    [[nodiscard]] std::size_t records_read() const { return records_; }
    /// The fraction of the file's bytes read so far.
    [[nodiscard]] double fraction_read() const {
        return size_ == 0 ? 1.0 : static_cast<double>(offset_) / static_cast<double>(size_);
    }

  private:
    std::filesystem::path path_;
    std::ifstream stream_;
    std::uint64_t offset_ = 0;
    std::uint64_t size_ = 0;
    std::size_t records_ = 0;
};

/// Appends one framed record to out (for writers and tests).
void append_tfrecord(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> data);

}  // namespace zopp::io::waymo
