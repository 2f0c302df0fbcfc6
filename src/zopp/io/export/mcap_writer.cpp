// SPDX-License-Identifier: MIT
#include "zopp/io/export/mcap_writer.hpp"

#include <algorithm>

#include <zlib.h>

namespace zopp::io::exports {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Opcode : std::uint8_t {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kStatistics = 0x0B,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

template <typename T>
void put(std::vector<std::uint8_t>& out, T value) {  // little-endian, as the spec
    for (std::size_t i = 0; i < sizeof(T); ++i)
        out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(value) >> (8 * i)));
}

void put_string(std::vector<std::uint8_t>& out, std::string_view s) {
    put(out, static_cast<std::uint32_t>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
}

// A record: opcode, uint64 content length, content.
void put_record(std::vector<std::uint8_t>& out, Opcode op, const std::vector<std::uint8_t>& c) {
    out.push_back(op);
    put(out, static_cast<std::uint64_t>(c.size()));
    out.insert(out.end(), c.begin(), c.end());
}

std::uint32_t crc32_of(const std::uint8_t* data, std::size_t n) {
    uLong crc = crc32(0L, Z_NULL, 0);
    while (n > 0) {
        const auto step = static_cast<uInt>(std::min<std::size_t>(n, 1U << 30));
        crc = crc32(crc, data, step);
        data += step, n -= step;
    }
    return static_cast<std::uint32_t>(crc);
}

}  // namespace

McapWriter::McapWriter(std::string_view profile, std::string_view library) {
    bytes_.assign(std::begin(kMagic), std::end(kMagic));
    std::vector<std::uint8_t> c;
    put_string(c, profile);
    put_string(c, library);
    put_record(bytes_, kHeader, c);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view json_schema) {
    schemas_.push_back({std::string(name), std::string(json_schema)});
    const auto id = static_cast<std::uint16_t>(schemas_.size());
    std::vector<std::uint8_t> c;
    put(c, id);
    put_string(c, name);
    put_string(c, "jsonschema");
    put_string(c, json_schema);
    put_record(bytes_, kSchema, c);
    return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema, std::string_view topic) {
    channels_.push_back({schema, std::string(topic)});
    const auto id = static_cast<std::uint16_t>(channels_.size());
    std::vector<std::uint8_t> c;
    put(c, id);
    put(c, schema);
    put_string(c, topic);
    put_string(c, "json");
    put(c, std::uint32_t{0});  // metadata: an empty map
    put_record(bytes_, kChannel, c);
    channel_counts_[id] = 0;
    return id;
}

void McapWriter::add_message(std::uint16_t channel,
                             std::uint64_t log_time_ns,
                             std::string_view data) {
    bytes_.push_back(kMessage);
    put(bytes_, static_cast<std::uint64_t>(2 + 4 + 8 + 8 + data.size()));
    put(bytes_, channel);
    put(bytes_, sequence_[channel]++);
    put(bytes_, log_time_ns);
    put(bytes_, log_time_ns);  // publish time
    bytes_.insert(bytes_.end(), data.begin(), data.end());
    ++channel_counts_[channel];
    ++message_count_;
    start_ns_ = std::min(start_ns_, log_time_ns);
    end_ns_ = std::max(end_ns_, log_time_ns);
}

std::vector<std::uint8_t> McapWriter::finish() {
    // The data section's CRC is left 0 ("not computed", which the spec allows): readers differ on
    // whether the header belongs to it. The summary CRC below is unambiguous and is written.
    std::vector<std::uint8_t> c;
    put(c, std::uint32_t{0});
    put_record(bytes_, kDataEnd, c);
    // Summary: schemas, channels, statistics, each group with its offset record.
    const std::uint64_t summary_start = bytes_.size();
    std::vector<std::uint8_t> offsets;
    const auto group = [&](Opcode op, std::uint64_t start) {
        offsets.push_back(kSummaryOffset);
        put(offsets, std::uint64_t{17});
        offsets.push_back(op);
        put(offsets, start);
        put(offsets, static_cast<std::uint64_t>(bytes_.size() - start));
    };
    std::uint64_t start = bytes_.size();
    for (std::size_t i = 0; i < schemas_.size(); ++i) {
        c.clear();
        put(c, static_cast<std::uint16_t>(i + 1));
        put_string(c, schemas_[i].name);
        put_string(c, "jsonschema");
        put_string(c, schemas_[i].data);
        put_record(bytes_, kSchema, c);
    }
    group(kSchema, start);
    start = bytes_.size();
    for (std::size_t i = 0; i < channels_.size(); ++i) {
        c.clear();
        put(c, static_cast<std::uint16_t>(i + 1));
        put(c, channels_[i].schema);
        put_string(c, channels_[i].topic);
        put_string(c, "json");
        put(c, std::uint32_t{0});
        put_record(bytes_, kChannel, c);
    }
    group(kChannel, start);
    start = bytes_.size();
    c.clear();
    put(c, message_count_);
    put(c, static_cast<std::uint16_t>(schemas_.size()));
    put(c, static_cast<std::uint32_t>(channels_.size()));
    put(c, std::uint32_t{0});  // attachments
    put(c, std::uint32_t{0});  // metadata
    put(c, std::uint32_t{0});  // chunks
    put(c, message_count_ ? start_ns_ : 0);
    put(c, end_ns_);
    put(c, static_cast<std::uint32_t>(channel_counts_.size() * 10));
    for (const auto& [id, count] : channel_counts_) {
        put(c, id);
        put(c, count);
    }
    put_record(bytes_, kStatistics, c);
    group(kStatistics, start);
    const std::uint64_t offsets_start = bytes_.size();
    bytes_.insert(bytes_.end(), offsets.begin(), offsets.end());
    // Footer: the CRC covers the summary section and the footer up to the CRC field itself.
    bytes_.push_back(kFooter);
    put(bytes_, std::uint64_t{20});
    put(bytes_, summary_start);
    put(bytes_, offsets_start);
    put(bytes_, crc32_of(bytes_.data() + summary_start, bytes_.size() - summary_start));
    bytes_.insert(bytes_.end(), std::begin(kMagic), std::end(kMagic));
    return std::move(bytes_);
}

}  // namespace zopp::io::exports
