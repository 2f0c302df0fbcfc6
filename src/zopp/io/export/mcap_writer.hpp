// SPDX-License-Identifier: MIT
// A minimal MCAP writer (https://mcap.dev/spec): magic, header, schemas, channels and messages
// in an unchunked data section, then a summary section (schemas, channels, statistics) with its
// summary offsets, the footer and the closing magic. The footer's summary CRC is computed
// (zlib's CRC-32, the spec's); the data section's is 0 (not computed). Written here because Debian
// packages no MCAP library and the container is small.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace zopp::io::exports {

class McapWriter {
  public:
    explicit McapWriter(std::string_view profile, std::string_view library);

    /// A JSON-schema schema; returns its id (1, 2, ...).
    std::uint16_t add_schema(std::string_view name, std::string_view json_schema);
    /// A JSON-encoded channel on topic; returns its id (1, 2, ...).
    std::uint16_t add_channel(std::uint16_t schema, std::string_view topic);
    void add_message(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data);

    /// The finished file (the writer is spent afterwards).
    [[nodiscard]] std::vector<std::uint8_t> finish();

  private:
    struct Schema {
        std::string name, data;
    };
    struct Channel {
        std::uint16_t schema = 0;
        std::string topic;
    };
    std::vector<std::uint8_t> bytes_;
    std::vector<Schema> schemas_;
    std::vector<Channel> channels_;
    std::map<std::uint16_t, std::uint64_t> channel_counts_;
    std::map<std::uint16_t, std::uint32_t> sequence_;
    std::uint64_t message_count_ = 0;
    std::uint64_t start_ns_ = UINT64_MAX;
    std::uint64_t end_ns_ = 0;
};

}  // namespace zopp::io::exports
