// SPDX-License-Identifier: MIT
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/points_io.hpp"

namespace zopp::io {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::vector<core::Track> sample_tracks() {
    core::Track car{7, core::ClassId::kCar, core::MotionState::kDynamic, {}};
    car.boxes.push_back({0, {{10.0, -2.0, 0.8}, {4.5, 1.9, 1.6}, 0.1}, 0.9, 230, 1});
    car.boxes.push_back({2, {{11.5, -2.0, 0.8}, {4.5, 1.9, 1.6}, 0.12}, 0.85, 3, 2});
    core::Track person{9, core::ClassId::kPedestrian, core::MotionState::kStatic, {}};
    person.boxes.push_back({1, {{3.0, 4.0, 0.9}, {0.6, 0.6, 1.8}, -3.0}, 1.0, 40, 0});
    return {car, person};
}

TEST(BoxesIo, RoundTrip) {
    test::TempDir dir;
    const auto tracks = sample_tracks();
    write_boxes(dir / "boxes.json", tracks);
    const auto back = read_boxes(dir / "boxes.json", 3);
    ASSERT_EQ(back.size(), 2U);
    EXPECT_EQ(back[0].id, 7U);
    EXPECT_EQ(back[0].class_id, core::ClassId::kCar);
    EXPECT_EQ(back[0].motion, core::MotionState::kDynamic);
    ASSERT_EQ(back[0].boxes.size(), 2U);
    EXPECT_EQ(back[0].boxes[1].frame, 2U);
    EXPECT_EQ(back[0].boxes[1].box.heading_rad, 0.12);
    EXPECT_EQ(back[0].boxes[1].difficulty, 2);
    EXPECT_EQ(back[1].boxes[0].difficulty, 0);  // not written, not read
    EXPECT_FALSE(read_file_text(dir / "boxes.json").find("\"difficulty\": 0") != std::string::npos);
    write_boxes(dir / "again.json", back);
    EXPECT_EQ(read_file_bytes(dir / "boxes.json"), read_file_bytes(dir / "again.json"));
}

// The long-axis choice's scores (optional per box): written, read back, and absent where not
// given; a reader of the format before them ignores the key like any unknown one.
TEST(BoxesIo, AxisScoresRoundTrip) {
    test::TempDir dir;
    auto tracks = sample_tracks();
    tracks[0].boxes[1].axis = core::AxisScores{1.25, 7.5, false, true};
    write_boxes(dir / "boxes.json", tracks);
    const std::string text = read_file_text(dir / "boxes.json");
    EXPECT_EQ(text.find("\"axis\""), text.rfind("\"axis\""));  // one box has it
    const auto back = read_boxes(dir / "boxes.json", 3);
    EXPECT_FALSE(back[0].boxes[0].axis.has_value());
    ASSERT_TRUE(back[0].boxes[1].axis.has_value());
    EXPECT_EQ(back[0].boxes[1].axis->cost_chosen, 1.25);
    EXPECT_EQ(back[0].boxes[1].axis->cost_other, 7.5);
    EXPECT_FALSE(back[0].boxes[1].axis->longer_is_length);
    EXPECT_TRUE(back[0].boxes[1].axis->hidden_tie_break);
    write_boxes(dir / "again.json", back);
    EXPECT_EQ(read_file_bytes(dir / "boxes.json"), read_file_bytes(dir / "again.json"));
}

void expect_error(const std::function<void(Json&)>& mutate, const std::string& message) {
    test::TempDir dir;
    write_boxes(dir / "boxes.json", sample_tracks());
    Json doc = load_json_file(dir / "boxes.json", kBoxesFormat);
    mutate(doc);
    write_json_atomic(dir / "boxes.json", doc);
    EXPECT_THAT([&] { (void)read_boxes(dir / "boxes.json", 3); },
                ThrowsMessage<InputError>(HasSubstr("boxes.json: " + message)));
}

TEST(BoxesIo, BadInput) {
    expect_error([](Json& d) { d["tracks"][1]["id"] = 7; }, "tracks[1].id: id 7 used twice");
    expect_error([](Json& d) { d["tracks"][0]["class"] = "road"; },
                 "tracks[0].class: \"road\" is not a thing class of the taxonomy");
    expect_error([](Json& d) { d["tracks"][0]["boxes"][1]["frame"] = 0; },
                 "tracks[0].boxes[1].frame: frames of a track must be strictly increasing");
    expect_error([](Json& d) { d["tracks"][0]["boxes"][1]["frame"] = 3; },
                 "tracks[0].boxes[1].frame: frame 3 beyond the sequence's 3 frames");
    expect_error(
        [](Json& d) {
            d["tracks"][0]["boxes"][0]["size"] = {4.5, 0.0, 1.6};
        },
        "tracks[0].boxes[0].size: length, width, height must be > 0");
    expect_error([](Json& d) { d["tracks"][0]["boxes"][0]["score"] = 1.5; },
                 "tracks[0].boxes[0].score: expected a score in [0, 1]");
    expect_error([](Json& d) { d["tracks"][0]["motion"] = "parked"; },
                 "tracks[0].motion: expected \"static\" or \"dynamic\", got \"parked\"");
    expect_error(
        [](Json& d) {
            d["tracks"][0]["boxes"][0]["center"] = {1.0, "x", 2.0};
        },
        "tracks[0].boxes[0].center[1]: expected a number, got string");
}

TEST(PointsIo, RoundTripAndValidation) {
    test::TempDir dir;
    const std::vector<core::PointLabel> labels{{1, 0, 7}, {18, 0, 0}, {0, 0, 0}};
    write_point_labels(dir / "000000.bin", labels);
    const auto back = read_point_labels(dir / "000000.bin", 3);
    ASSERT_EQ(back.size(), 3U);
    EXPECT_EQ(back[0].instance_id, 7U);
    EXPECT_EQ(back[1].class_id, 18);
    EXPECT_EQ(read_file_bytes(dir / "000000.bin").size(), 24U);
    EXPECT_THAT([&] { (void)read_point_labels(dir / "000000.bin", 4); },
                ThrowsMessage<InputError>(HasSubstr("has labels for 3 points, the frame has 4")));
    write_point_labels(dir / "bad.bin", {{24, 0, 0}});
    EXPECT_THAT([&] { (void)read_point_labels(dir / "bad.bin"); },
                ThrowsMessage<InputError>(HasSubstr("point 0 has class id 24 (valid: 0..23)")));
    write_text_atomic(dir / "short.bin", "12345");
    EXPECT_THAT([&] { (void)read_point_labels(dir / "short.bin"); },
                ThrowsMessage<InputError>(HasSubstr("not a multiple of the 8-byte label record")));
}

}  // namespace
// Writes inside a DeferredSync are whole files at once (temporary + rename) and flush() syncs
// them; the deferral ends with the object, nested ones included.
TEST(AtomicFile, DeferredSyncWritesWholeFilesAndFlushes) {
    const test::TempDir dir;
    {
        const DeferredSync outer(dir.path());
        {
            const DeferredSync inner(dir.path());
            EXPECT_TRUE(sync_deferred());
        }
        EXPECT_TRUE(sync_deferred());
        write_text_atomic(dir.path() / "a.txt", "deferred");
        EXPECT_EQ(read_file_text(dir.path() / "a.txt"), "deferred");
        EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                                std::filesystem::directory_iterator()),
                  1);  // no temporary left beside it
        EXPECT_NO_THROW(outer.flush());
    }
    EXPECT_FALSE(sync_deferred());
    const DeferredSync missing(dir.path() / "nope");
    EXPECT_THAT([&] { missing.flush(); },
                ThrowsMessage<std::runtime_error>(HasSubstr("nope: cannot flush to disk")));
}

}  // namespace zopp::io
