// SPDX-License-Identifier: MIT
// The MCAP container read back by the tests' own reader (mcap_reader.hpp).
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/export/mcap_reader.hpp"
#include "zopp/io/export/mcap_writer.hpp"

namespace zopp {
namespace {

TEST(Mcap, WriterOutputReadsBackRecordByRecord) {
    io::exports::McapWriter writer("", "test");
    const auto scene =
        writer.add_channel(writer.add_schema("foxglove.SceneUpdate", "{}"), "/boxes");
    const auto cloud = writer.add_channel(writer.add_schema("foxglove.PointCloud", "{}"), "/lidar");
    for (std::uint64_t t = 0; t < 5; ++t) {
        writer.add_message(scene, t * 100, "{\"entities\":[]}");
        if (t % 2 == 0) writer.add_message(cloud, t * 100, "{}");
    }
    const std::vector<std::uint8_t> bytes = writer.finish();
    const test::McapSummary s = test::read_mcap(bytes);
    EXPECT_TRUE(s.data_end);
    EXPECT_EQ(s.schemas.at(1), "foxglove.SceneUpdate");
    EXPECT_EQ(s.schemas.at(2), "foxglove.PointCloud");
    EXPECT_EQ(s.topics.at(scene), "/boxes");
    EXPECT_EQ(s.messages.at(scene), 5U);
    EXPECT_EQ(s.messages.at(cloud), 3U);
    EXPECT_EQ(s.statistics_messages, 8U);
    EXPECT_EQ(s.summary_offsets, 3U);  // schemas, channels, statistics
    EXPECT_GT(s.summary_start, 0U);
    EXPECT_EQ(bytes[s.summary_offset_start], 0x0E);
}

}  // namespace
}  // namespace zopp
