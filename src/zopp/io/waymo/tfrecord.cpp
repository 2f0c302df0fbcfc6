// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/tfrecord.hpp"

#include <cstring>
#include <string>

#include "zopp/io/error.hpp"
#include "zopp/io/waymo/crc32c.hpp"

namespace zopp::io::waymo {
namespace {

constexpr std::size_t kHeaderBytes = 12;  // uint64 length + uint32 CRC of it
constexpr std::size_t kFooterBytes = 4;   // uint32 CRC of the data

template <typename T>
T load_le(const std::uint8_t* p) {
    // The container is little-endian, like every machine zopp builds on.
    T value;
    std::memcpy(&value, p, sizeof(T));
    return value;
}

template <typename T>
void store_le(std::vector<std::uint8_t>& out, T value) {
    std::uint8_t buffer[sizeof(T)];
    std::memcpy(buffer, &value, sizeof(T));
    out.insert(out.end(), buffer, buffer + sizeof(T));
}

}  // namespace

std::vector<std::span<const std::uint8_t>> split_tfrecords(const std::filesystem::path& path,
                                                           std::span<const std::uint8_t> bytes) {
    std::vector<std::span<const std::uint8_t>> records;
    std::size_t offset = 0;
    while (offset < bytes.size()) {
        const std::string where = "record " + std::to_string(records.size()) + " (at byte " +
                                  std::to_string(offset) + ")";
        if (bytes.size() - offset < kHeaderBytes) {
            throw InputError(path, where + ": truncated: " + std::to_string(bytes.size() - offset) +
                                       " bytes left, a record header needs 12");
        }
        const std::uint8_t* header = bytes.data() + offset;
        if (load_le<std::uint32_t>(header + 8) != masked_crc32c({header, 8})) {
            throw InputError(path, where + ": length CRC mismatch (corrupted file)");
        }
        const auto length = load_le<std::uint64_t>(header);
        const std::size_t left = bytes.size() - offset - kHeaderBytes;
        if (length > left || left - length < kFooterBytes) {
            throw InputError(path, where + ": truncated: the record declares " +
                                       std::to_string(length) + " data bytes, " +
                                       std::to_string(left) + " bytes are left");
        }
        const std::span<const std::uint8_t> data(header + kHeaderBytes,
                                                 static_cast<std::size_t>(length));
        if (load_le<std::uint32_t>(data.data() + data.size()) != masked_crc32c(data)) {
            throw InputError(path, where + ": data CRC mismatch (corrupted file)");
        }
        records.push_back(data);
        offset += kHeaderBytes + data.size() + kFooterBytes;
    }
    return records;
}

TfRecordReader::TfRecordReader(std::filesystem::path path) : path_(std::move(path)) {
    if (!std::filesystem::is_regular_file(path_)) throw InputError(path_, "no such file");
    size_ = std::filesystem::file_size(path_);
    stream_.open(path_, std::ios::binary);
    if (!stream_) throw InputError(path_, "cannot open");
}

bool TfRecordReader::next(std::vector<std::uint8_t>& data) {
    if (offset_ == size_) return false;
    const std::string where =
        "record " + std::to_string(records_) + " (at byte " + std::to_string(offset_) + ")";
    const std::uint64_t left = size_ - offset_;
    if (left < kHeaderBytes) {
        throw InputError(path_, where + ": truncated: " + std::to_string(left) +
                                    " bytes left, a record header needs 12");
    }
    std::uint8_t header[kHeaderBytes];
    if (!stream_.read(reinterpret_cast<char*>(header), kHeaderBytes)) {
        throw InputError(path_, where + ": read failed");
    }
    if (load_le<std::uint32_t>(header + 8) != masked_crc32c({header, 8})) {
        throw InputError(path_, where + ": length CRC mismatch (corrupted file)");
    }
    const auto length = load_le<std::uint64_t>(header);
    const std::uint64_t body = left - kHeaderBytes;
    if (length > body || body - length < kFooterBytes) {
        throw InputError(path_, where + ": truncated: the record declares " +
                                    std::to_string(length) + " data bytes, " +
                                    std::to_string(body) + " bytes are left");
    }
    data.resize(static_cast<std::size_t>(length) + kFooterBytes);
    if (!stream_.read(reinterpret_cast<char*>(data.data()),
                      static_cast<std::streamsize>(data.size()))) {
        throw InputError(path_, where + ": read failed");
    }
    const std::uint32_t stored = load_le<std::uint32_t>(data.data() + length);
    data.resize(static_cast<std::size_t>(length));
    if (stored != masked_crc32c(data)) {
        throw InputError(path_, where + ": data CRC mismatch (corrupted file)");
    }
    offset_ += kHeaderBytes + length + kFooterBytes;
    ++records_;
    return true;
}

void append_tfrecord(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> data) {
    const std::size_t start = out.size();
    store_le<std::uint64_t>(out, data.size());
    store_le<std::uint32_t>(out, masked_crc32c({out.data() + start, 8}));
    out.insert(out.end(), data.begin(), data.end());
    store_le<std::uint32_t>(out, masked_crc32c(data));
}

}  // namespace zopp::io::waymo
