// SPDX-License-Identifier: MIT
// A small MCAP reader written from the spec (mcap.dev/spec), for the tests: magic at both ends,
// every record's opcode and length, schema names, channel topics, messages per channel, the
// statistics record and the summary offsets.
#pragma once

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace zopp::test {

struct McapSummary {
    std::map<std::uint16_t, std::string> schemas;  // id -> name
    std::map<std::uint16_t, std::string> topics;   // channel id -> topic
    std::map<std::uint16_t, std::uint64_t> messages;
    std::uint64_t statistics_messages = 0;
    std::uint64_t summary_start = 0;
    std::uint64_t summary_offset_start = 0;
    std::size_t summary_offsets = 0;
    bool data_end = false;
};

template <typename T>
inline T get(const std::vector<std::uint8_t>& b, std::size_t& at) {
    T v{};
    std::memcpy(&v, b.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
}

inline std::string get_string(const std::vector<std::uint8_t>& b, std::size_t& at) {
    const auto n = get<std::uint32_t>(b, at);
    std::string s(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
    at += n;
    return s;
}

inline McapSummary read_mcap(const std::vector<std::uint8_t>& b) {
    static const std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
    McapSummary out;
    EXPECT_GE(b.size(), 16U);
    EXPECT_EQ(std::memcmp(b.data(), magic, 8), 0);
    EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, magic, 8), 0);
    std::size_t at = 8;
    bool in_summary = false;
    while (at < b.size() - 8) {
        const std::uint8_t op = b[at++];
        const auto length = get<std::uint64_t>(b, at);
        const std::size_t end = at + length;
        EXPECT_LE(end, b.size() - 8) << "record overruns the file";
        if (end > b.size() - 8) break;
        std::size_t p = at;
        if (op == 0x03) {
            const auto id = get<std::uint16_t>(b, p);
            out.schemas[id] = get_string(b, p);
            EXPECT_EQ(get_string(b, p), "jsonschema");
        } else if (op == 0x04) {
            const auto id = get<std::uint16_t>(b, p);
            get<std::uint16_t>(b, p);
            out.topics[id] = get_string(b, p);
            EXPECT_EQ(get_string(b, p), "json");
        } else if (op == 0x05) {
            EXPECT_FALSE(in_summary);
            ++out.messages[get<std::uint16_t>(b, p)];
        } else if (op == 0x0F) {
            out.data_end = true;
            in_summary = true;
        } else if (op == 0x0B) {
            out.statistics_messages = get<std::uint64_t>(b, p);
        } else if (op == 0x0E) {
            ++out.summary_offsets;
        } else if (op == 0x02) {
            out.summary_start = get<std::uint64_t>(b, p);
            out.summary_offset_start = get<std::uint64_t>(b, p);
        }
        at = end;
    }
    EXPECT_EQ(at, b.size() - 8);
    return out;
}

}  // namespace zopp::test
