// SPDX-License-Identifier: MIT
// Zip layout (PKWARE APPNOTE 6.3): per member a local header + data, then the central directory,
// then the end-of-central-directory record. Only what numpy reads and writes is supported: no
// encryption, no multi-disk archives, methods 0 (stored) and 8 (deflate).
#include "zopp/io/npz.hpp"

#include <initializer_list>
#include <limits>
#include <stdexcept>

#include <zlib.h>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io {
namespace {

constexpr std::uint32_t kLocalHeader = 0x04034b50;
constexpr std::uint32_t kCentralHeader = 0x02014b50;
constexpr std::uint32_t kEndOfCentral = 0x06054b50;
constexpr std::uint16_t kDosDate1980 = (0 << 9) | (1 << 5) | 1;  // 1980-01-01: reproducible

void put16(std::vector<std::uint8_t>& out, std::uint32_t v) {
    out.push_back(static_cast<std::uint8_t>(v));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    put16(out, v & 0xFFFF);
    put16(out, v >> 16);
}

class ByteReader {
  public:
    explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
    [[nodiscard]] std::uint32_t u16(std::size_t at) const {
        check(at, 2);
        return bytes_[at] | (static_cast<std::uint32_t>(bytes_[at + 1]) << 8);
    }
    [[nodiscard]] std::uint32_t u32(std::size_t at) const { return u16(at) | (u16(at + 2) << 16); }
    [[nodiscard]] std::uint64_t u64(std::size_t at) const {
        return u32(at) | (static_cast<std::uint64_t>(u32(at + 4)) << 32);
    }
    [[nodiscard]] std::span<const std::uint8_t> slice(std::size_t at, std::size_t n) const {
        check(at, n);
        return bytes_.subspan(at, n);
    }
    [[nodiscard]] std::size_t size() const { return bytes_.size(); }

  private:
    void check(std::size_t at, std::size_t n) const {
        if (at > bytes_.size() || n > bytes_.size() - at) {
            throw std::invalid_argument("truncated zip archive");
        }
    }
    std::span<const std::uint8_t> bytes_;
};

std::uint32_t crc_of(std::span<const std::uint8_t> data, std::uint32_t crc = 0) {
    uLong value = crc;
    // zlib takes uInt lengths: feed large buffers in pieces.
    std::size_t done = 0;
    while (done < data.size()) {
        const std::size_t n = std::min<std::size_t>(data.size() - done, 1U << 30);
        value = crc32(value, data.data() + done, static_cast<uInt>(n));
        done += n;
    }
    return static_cast<std::uint32_t>(value);
}

std::span<const std::uint8_t> as_bytes(const std::string& text) {
    return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

// Deflates the pieces as one raw stream appended to out; returns the compressed size.
std::size_t deflate_append(std::initializer_list<std::span<const std::uint8_t>> pieces,
                           int level,
                           std::vector<std::uint8_t>& out) {
    z_stream stream{};
    if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
        throw std::runtime_error("zlib deflateInit2 failed");
    }
    std::size_t total = 0;
    for (const auto& piece : pieces)
        total += piece.size();
    const std::size_t start = out.size();
    out.resize(start + deflateBound(&stream, static_cast<uLong>(total)));
    stream.next_out = out.data() + start;
    stream.avail_out = static_cast<uInt>(out.size() - start);
    int status = Z_OK;
    const auto* last = pieces.end() - 1;
    for (const auto* piece = pieces.begin(); piece != pieces.end(); ++piece) {
        stream.next_in = const_cast<Bytef*>(piece->data());
        stream.avail_in = static_cast<uInt>(piece->size());
        status = deflate(&stream, piece == last ? Z_FINISH : Z_NO_FLUSH);
        if (status == Z_STREAM_ERROR) break;
    }
    const std::size_t produced = stream.total_out;
    deflateEnd(&stream);
    if (status != Z_STREAM_END) throw std::runtime_error("zlib deflate failed");
    out.resize(start + produced);
    return produced;
}

// Deflate makes at most 1032 bytes from one (RFC 1951: a 258-byte match costs at least 2 bits).
constexpr std::uint64_t kMaxDeflateRatio = 1032;

std::vector<std::uint8_t> inflate_raw(std::span<const std::uint8_t> data, std::uint64_t size) {
    // The declared size is checked before it is allocated: a member header claiming 2^60 bytes
    // (or 4 GB from a few bytes) is corrupt, not an allocation.
    if (size / kMaxDeflateRatio > data.size() || size > std::numeric_limits<uInt>::max()) {
        throw std::invalid_argument("a member declares " + std::to_string(size) +
                                    " bytes, more than its " + std::to_string(data.size()) +
                                    " deflated bytes can hold");
    }
    std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
    z_stream stream{};
    if (inflateInit2(&stream, -15) != Z_OK) throw std::runtime_error("zlib inflateInit2 failed");
    stream.next_in = const_cast<Bytef*>(data.data());
    stream.avail_in = static_cast<uInt>(data.size());
    stream.next_out = out.data();
    stream.avail_out = static_cast<uInt>(out.size());
    const int status = inflate(&stream, Z_FINISH);
    const std::size_t produced = stream.total_out;
    inflateEnd(&stream);
    if (status != Z_STREAM_END || produced != size) {
        throw std::invalid_argument("corrupt deflate data");
    }
    return out;
}

struct Member {
    std::string name;
    std::uint16_t method = 0;
    std::uint32_t crc = 0;
    std::uint64_t compressed_size = 0;
    std::uint64_t size = 0;
    std::uint64_t local_offset = 0;
};

// Central-directory fields at 0xFFFFFFFF are in the zip64 extra field (id 0x0001), in the
// order size, compressed size, local offset, each present only if its 32-bit field overflowed.
void apply_zip64_extra(const ByteReader& in,
                       std::size_t extra,
                       std::size_t extra_length,
                       Member& member) {
    const std::size_t end = extra + extra_length;
    while (extra + 4 <= end) {
        const std::uint32_t id = in.u16(extra);
        const std::uint32_t length = in.u16(extra + 2);
        std::size_t at = extra + 4;
        if (id == 0x0001) {
            if (member.size == 0xFFFFFFFF) member.size = in.u64(at), at += 8;
            if (member.compressed_size == 0xFFFFFFFF) member.compressed_size = in.u64(at), at += 8;
            if (member.local_offset == 0xFFFFFFFF) member.local_offset = in.u64(at);
            return;
        }
        extra += 4 + length;
    }
    throw std::invalid_argument("zip64 sizes without a zip64 extra field");
}

}  // namespace

std::vector<std::uint8_t> encode_npz(const NpzEntries& arrays, int level) {
    if (level < 0 || level > 9) throw std::invalid_argument("npz level must be 0..9");
    // Members go straight into the output buffer: no concatenated .npy copy per member.
    std::size_t capacity = 22;
    for (const auto& [name, array] : arrays)
        capacity += 2 * (46 + name.size() + 4) + 128 + array.data.size();
    std::vector<std::uint8_t> out;
    out.reserve(capacity);
    std::vector<std::uint8_t> central;
    for (const auto& [name, array] : arrays) {
        const std::string member = name + ".npy";
        const std::string preamble = npy_preamble(array);
        const std::size_t size = preamble.size() + array.data.size();
        if (size >= 0xFFFFFFFF || out.size() + size >= 0xFFFFFFFF) {
            throw std::invalid_argument("npz over 4 GiB: zip64 writing is not supported");
        }
        const std::uint32_t crc = crc_of(array.data, crc_of(as_bytes(preamble)));
        const std::uint16_t method = level > 0 ? 8 : 0;
        const auto offset = static_cast<std::uint32_t>(out.size());
        auto header = [&](std::vector<std::uint8_t>& to, bool is_central, std::size_t stored_size) {
            put32(to, is_central ? kCentralHeader : kLocalHeader);
            if (is_central) put16(to, 20);  // version made by
            put16(to, 20);                  // version needed: deflate
            put16(to, 0);                   // flags
            put16(to, method);
            put16(to, 0);  // time
            put16(to, kDosDate1980);
            put32(to, crc);
            put32(to, static_cast<std::uint32_t>(stored_size));
            put32(to, static_cast<std::uint32_t>(size));
            put16(to, static_cast<std::uint32_t>(member.size()));
            put16(to, 0);  // extra length
            if (is_central) {
                put16(to, 0);  // comment length
                put16(to, 0);  // disk
                put16(to, 0);  // internal attributes
                put32(to, 0);  // external attributes
                put32(to, offset);
            }
            to.insert(to.end(), member.begin(), member.end());
        };
        // The local header's sizes are patched once the compressed size is known.
        header(out, false, 0);
        std::size_t stored_size = size;
        if (level > 0) {
            stored_size = deflate_append({as_bytes(preamble), array.data}, level, out);
        } else {
            out.insert(out.end(), preamble.begin(), preamble.end());
            out.insert(out.end(), array.data.begin(), array.data.end());
        }
        for (int i = 0; i < 4; ++i) {
            out[offset + 18 + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(stored_size >> (8 * i));
        }
        header(central, true, stored_size);
    }
    const auto central_offset = static_cast<std::uint32_t>(out.size());
    out.insert(out.end(), central.begin(), central.end());
    put32(out, kEndOfCentral);
    put16(out, 0);
    put16(out, 0);
    put16(out, static_cast<std::uint32_t>(arrays.size()));
    put16(out, static_cast<std::uint32_t>(arrays.size()));
    put32(out, static_cast<std::uint32_t>(central.size()));
    put32(out, central_offset);
    put16(out, 0);  // comment length
    return out;
}

std::map<std::string, NpyArray> decode_npz(std::span<const std::uint8_t> bytes) {
    const ByteReader in(bytes);
    // The end record is the last 22 bytes, unless the archive has a comment (up to 64 KiB).
    if (bytes.size() < 22) throw std::invalid_argument("not a zip archive (too short)");
    std::size_t end = bytes.size() - 22;
    const std::size_t lowest = bytes.size() > 22 + 0xFFFF ? bytes.size() - 22 - 0xFFFF : 0;
    while (in.u32(end) != kEndOfCentral) {
        if (end == lowest) throw std::invalid_argument("not a zip archive (no end record)");
        --end;
    }
    const std::uint32_t count = in.u16(end + 10);
    std::size_t at = in.u32(end + 16);
    std::map<std::string, NpyArray> arrays;
    for (std::uint32_t i = 0; i < count; ++i) {
        if (in.u32(at) != kCentralHeader) throw std::invalid_argument("corrupt zip directory");
        Member member;
        if (in.u16(at + 8) & 1U) throw std::invalid_argument("encrypted zip members not supported");
        member.method = static_cast<std::uint16_t>(in.u16(at + 10));
        member.crc = in.u32(at + 16);
        member.compressed_size = in.u32(at + 20);
        member.size = in.u32(at + 24);
        const std::size_t name_length = in.u16(at + 28);
        const std::size_t extra_length = in.u16(at + 30);
        const std::size_t comment_length = in.u16(at + 32);
        member.local_offset = in.u32(at + 42);
        const auto name = in.slice(at + 46, name_length);
        member.name.assign(name.begin(), name.end());
        if (member.size == 0xFFFFFFFF || member.compressed_size == 0xFFFFFFFF ||
            member.local_offset == 0xFFFFFFFF) {
            apply_zip64_extra(in, at + 46 + name_length, extra_length, member);
        }
        at += 46 + name_length + extra_length + comment_length;

        if (in.u32(member.local_offset) != kLocalHeader) {
            throw std::invalid_argument("corrupt zip member " + member.name);
        }
        const std::size_t data_at = member.local_offset + 30 + in.u16(member.local_offset + 26) +
                                    in.u16(member.local_offset + 28);
        const auto data = in.slice(data_at, member.compressed_size);
        std::vector<std::uint8_t> raw;
        if (member.method == 0) {
            if (member.compressed_size != member.size) {
                throw std::invalid_argument("corrupt stored member " + member.name);
            }
            raw.assign(data.begin(), data.end());
        } else if (member.method == 8) {
            raw = inflate_raw(data, member.size);
        } else {
            throw std::invalid_argument("zip method " + std::to_string(member.method) +
                                        " not supported (member " + member.name + ")");
        }
        if (crc_of(raw) != member.crc) {
            throw std::invalid_argument("CRC mismatch in member " + member.name + ": corrupt");
        }
        std::string key = member.name;
        if (key.ends_with(".npy")) key.resize(key.size() - 4);
        try {
            arrays[key] = decode_npy(std::move(raw));
        } catch (const std::invalid_argument& error) {
            throw std::invalid_argument("member " + member.name + ": " + error.what());
        }
    }
    return arrays;
}

void write_npz(const std::filesystem::path& path, const NpzEntries& arrays, int level) {
    write_file_atomic(path, encode_npz(arrays, level));
}

std::map<std::string, NpyArray> read_npz(const std::filesystem::path& path) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    try {
        return decode_npz(bytes);
    } catch (const std::invalid_argument& error) {
        throw InputError(path, error.what());
    }
}

}  // namespace zopp::io
