// SPDX-License-Identifier: MIT
#include "zopp/io/sequence_io.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"

namespace zopp::io {
namespace {

using ::testing::HasSubstr;

// Every regular file under root, relative to it.
std::vector<std::filesystem::path> files_under(const std::filesystem::path& root) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        if (entry.is_regular_file()) files.push_back(std::filesystem::relative(entry.path(), root));
    }
    std::sort(files.begin(), files.end());
    return files;
}

TEST(SequenceIo, WriteReadWriteIsByteExact) {
    test::TempDir dir;
    test::write_test_sequence(dir / "a", 3);
    const SequenceReader reader(dir / "a");
    write_sequence_info(dir / "b", reader.info());
    write_poses(dir / "b", reader.poses());
    for (std::size_t i = 0; i < reader.frame_count(); ++i) {
        write_frame(dir / "b", reader.info(), reader.read_frame(i));
    }
    const auto files_a = files_under(dir / "a");
    ASSERT_EQ(files_a, files_under(dir / "b"));
    EXPECT_EQ(files_a.size(),
              2U + 3U * 3U);  // sequence.json, poses.json, 3 x (1 LiDAR + 2 cameras)
    for (const auto& file : files_a) {
        EXPECT_EQ(read_file_bytes(dir / "a" / file), read_file_bytes(dir / "b" / file)) << file;
    }
}

TEST(SequenceIo, ReadBackEqualsWhatWasWritten) {
    test::TempDir dir;
    test::write_test_sequence(dir.path(), 2);
    const core::SequenceInfo expected = test::test_sequence_info(2);
    const SequenceReader reader(dir.path());
    const core::SequenceInfo& info = reader.info();
    EXPECT_EQ(info.name, expected.name);
    EXPECT_EQ(info.frame_count, 2U);
    ASSERT_EQ(info.cameras.size(), 2U);
    EXPECT_TRUE(
        info.cameras[1].T_vehicle_camera.is_approx(expected.cameras[1].T_vehicle_camera, 0.0));
    EXPECT_EQ(info.cameras[1].model.distortion().k1, -0.05);
    EXPECT_EQ(info.cameras[1].model.intrinsics().cy, 23.75);
    EXPECT_TRUE(info.lidars[0].T_vehicle_lidar.is_approx(expected.lidars[0].T_vehicle_lidar, 0.0));
    const core::Frame frame = reader.read_frame(1);
    const core::Frame written = test::test_frame(expected, 1);
    ASSERT_EQ(frame.lidar[0].size(), written.lidar[0].size());
    EXPECT_EQ(0, std::memcmp(frame.lidar[0].points.data(), written.lidar[0].points.data(),
                             written.lidar[0].size() * sizeof(core::PointXYZI)));
    EXPECT_EQ(frame.images[1].pixels, written.images[1].pixels);  // PNG is lossless
    EXPECT_EQ(frame.pose.timestamp_s, 1000.1);
}

// Writes a valid sequence, lets mutate() break it, and returns the error message of opening it
// and reading every frame.
std::string error_of(const std::function<void(const std::filesystem::path&)>& mutate) {
    test::TempDir dir;
    test::write_test_sequence(dir.path(), 2);
    mutate(dir.path());
    try {
        const SequenceReader reader(dir.path());
        for (std::size_t i = 0; i < reader.frame_count(); ++i)
            (void)reader.read_frame(i);
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
        // Return the message relative to the temp folder so tests can match file names.
        return message.substr(
            message.find(dir.path().string()) == 0 ? dir.path().string().size() + 1 : 0);
    }
    return "no error";
}

void replace_in_file(const std::filesystem::path& path,
                     const std::string& from,
                     const std::string& to) {
    std::string text = read_file_text(path);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    write_text_atomic(path, text);
}

// gt_point_labels: written when given, read back; absent reads as "" (older sequences).
TEST(SequenceIo, GtPointLabelsFieldIsOptional) {
    test::TempDir dir;
    test::write_test_sequence(dir.path(), 2);
    EXPECT_EQ(read_gt_point_labels(dir.path()), "");
    const core::SequenceInfo info = SequenceReader(dir.path()).info();
    write_sequence_info(dir.path(), info, kPointLabelsFromBoxes);
    EXPECT_EQ(read_gt_point_labels(dir.path()), kPointLabelsFromBoxes);
    EXPECT_EQ(SequenceReader(dir.path()).info().name, info.name);
    write_sequence_info(dir.path(), info, kPointLabelsAnnotated);
    EXPECT_EQ(read_gt_point_labels(dir.path()), kPointLabelsAnnotated);
}

TEST(SequenceIoBadInput, UnknownGtPointLabels) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  replace_in_file(dir / "sequence.json", "\"frame_count\"",
                                  "\"gt_point_labels\": \"guessed\", \"frame_count\"");
              }),
              "sequence.json: gt_point_labels: must be \"annotated\" or \"from_boxes\", got "
              "\"guessed\"");
}

// beam_elevations_deg: a LiDAR's beam table, written when known and read back exactly; absent
// reads as empty (sequences written before the field).
TEST(SequenceIo, BeamTableIsOptionalAndReadBack) {
    test::TempDir dir;
    test::write_test_sequence(dir.path(), 2);
    EXPECT_THAT(read_file_text(dir / "sequence.json"),
                ::testing::Not(HasSubstr("beam_elevations_deg")));
    core::SequenceInfo info = SequenceReader(dir.path()).info();
    EXPECT_TRUE(info.lidars[0].beam_elevations_deg.empty());
    info.lidars[0].beam_elevations_deg = {-30.667, -1.0 / 3.0, 0.0, 10.667};
    write_sequence_info(dir.path(), info);
    EXPECT_EQ(SequenceReader(dir.path()).info().lidars[0].beam_elevations_deg,
              info.lidars[0].beam_elevations_deg);
}

std::string beam_table_error(const Json& table) {
    return error_of([&](const auto& dir) {
        Json doc = load_json_file(dir / "sequence.json", kSequenceFormat);
        doc["lidars"][0]["beam_elevations_deg"] = table;
        write_json_atomic(dir / "sequence.json", doc);
    });
}

TEST(SequenceIoBadInput, BeamTable) {
    EXPECT_EQ(beam_table_error(Json::array()),
              "sequence.json: lidars[0].beam_elevations_deg: must list at least one beam (leave "
              "the field out when unknown)");
    EXPECT_EQ(beam_table_error({-10.0, 2.0, 1.0}),
              "sequence.json: lidars[0].beam_elevations_deg[2]: not above the previous beam's 2 "
              "(beams ascending, each once)");
    EXPECT_EQ(beam_table_error({-10.0, 90.0}),
              "sequence.json: lidars[0].beam_elevations_deg[1]: must lie strictly between -90 "
              "and 90 degrees");
    EXPECT_THAT(beam_table_error("up"), HasSubstr("sequence.json: lidars[0].beam_elevations_deg"));
}

TEST(SequenceIoBadInput, MissingSequenceJson) {
    EXPECT_EQ(error_of([](const auto& dir) { std::filesystem::remove(dir / "sequence.json"); }),
              "sequence.json: file not found");
}

TEST(SequenceIoBadInput, MalformedSequenceJson) {
    EXPECT_THAT(error_of([](const auto& dir) {
                    const std::string text = read_file_text(dir / "sequence.json");
                    write_text_atomic(dir / "sequence.json", text.substr(0, text.size() / 2));
                }),
                HasSubstr("sequence.json: not valid JSON"));
}

TEST(SequenceIoBadInput, WrongFormat) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  replace_in_file(dir / "sequence.json", "zopp-sequence/1", "zopp-sequence/9");
              }),
              "sequence.json: format: expected \"zopp-sequence/1\", got \"zopp-sequence/9\"");
}

TEST(SequenceIoBadInput, MissingField) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  replace_in_file(dir / "sequence.json", "\"frame_rate_hz\"", "\"frame_rate\"");
              }),
              "sequence.json: frame_rate_hz: missing");
}

TEST(SequenceIoBadInput, WrongIntrinsicsLength) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  Json doc = load_json_file(dir / "sequence.json", kSequenceFormat);
                  doc["cameras"][1]["K"] = {50.0, 50.0, 32.0};
                  write_json_atomic(dir / "sequence.json", doc);
              }),
              "sequence.json: cameras[1].K: expected 4 numbers, got 3");
}

TEST(SequenceIoBadInput, PrincipalPointOutsideImage) {
    EXPECT_THAT(error_of([](const auto& dir) {
                    Json doc = load_json_file(dir / "sequence.json", kSequenceFormat);
                    doc["cameras"][0]["K"] = {50.0, 50.0, 320.0, 24.0};
                    write_json_atomic(dir / "sequence.json", doc);
                }),
                HasSubstr("sequence.json: cameras[0].K: principal point (320, 24) lies outside "
                          "the 64x48 image: inconsistent calibration"));
}

TEST(SequenceIoBadInput, NonOrthonormalExtrinsic) {
    EXPECT_THAT(error_of([](const auto& dir) {
                    Json doc = load_json_file(dir / "sequence.json", kSequenceFormat);
                    doc["lidars"][0]["T_vehicle_lidar"][0][0] = 1.1;
                    write_json_atomic(dir / "sequence.json", doc);
                }),
                HasSubstr("sequence.json: lidars[0].T_vehicle_lidar: not a rigid transform: "
                          "rotation is not orthonormal"));
}

TEST(SequenceIoBadInput, DuplicateSensorName) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  Json doc = load_json_file(dir / "sequence.json", kSequenceFormat);
                  doc["cameras"][1]["name"] = "FRONT";
                  write_json_atomic(dir / "sequence.json", doc);
              }),
              "sequence.json: cameras[1].name: \"FRONT\" is used twice");
}

TEST(SequenceIoBadInput, PoseNotOrthonormal) {
    EXPECT_THAT(error_of([](const auto& dir) {
                    Json doc = load_json_file(dir / "poses.json", kPosesFormat);
                    doc["frames"][1]["T_world_vehicle"][1][1] = 0.5;
                    write_json_atomic(dir / "poses.json", doc);
                }),
                HasSubstr("poses.json: frames[1].T_world_vehicle: not a rigid transform: rotation "
                          "is not orthonormal"));
}

TEST(SequenceIoBadInput, PoseCountMismatch) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  Json doc = load_json_file(dir / "poses.json", kPosesFormat);
                  doc["frames"].erase(1);
                  write_json_atomic(dir / "poses.json", doc);
              }),
              "poses.json: frames: has 1 poses, sequence.json says 2 frames");
}

TEST(SequenceIoBadInput, TimestampsNotIncreasing) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  Json doc = load_json_file(dir / "poses.json", kPosesFormat);
                  doc["frames"][1]["timestamp"] = 999.0;
                  write_json_atomic(dir / "poses.json", doc);
              }),
              "poses.json: frames[1].timestamp: not after the previous frame's (1000)");
}

TEST(SequenceIoBadInput, LidarSizeNotAMultipleOfTheRecord) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  const auto path = lidar_file(dir, 1, "TOP");
                  std::vector<std::uint8_t> bytes = read_file_bytes(path);
                  bytes.resize(bytes.size() - 5);
                  write_file_atomic(path, bytes);
              }),
              "frames/000001/lidar_TOP.bin: size 1611 bytes is not a multiple of the 16-byte "
              "point record (float32 x, y, z, intensity): truncated?");
}

TEST(SequenceIoBadInput, LidarWithNaN) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  core::PointCloud cloud = read_lidar_file(lidar_file(dir, 0, "TOP"));
                  cloud.points[42].z = std::numeric_limits<float>::quiet_NaN();
                  write_lidar_file(lidar_file(dir, 0, "TOP"), cloud);
              }),
              "frames/000000/lidar_TOP.bin: point 42 is not finite (NaN or inf)");
}

TEST(SequenceIoBadInput, EmptyLidar) {
    EXPECT_EQ(error_of([](const auto& dir) { write_lidar_file(lidar_file(dir, 0, "TOP"), {}); }),
              "frames/000000/lidar_TOP.bin: empty point cloud (0 points)");
}

TEST(SequenceIoBadInput, MissingLidar) {
    EXPECT_EQ(error_of([](const auto& dir) { std::filesystem::remove(lidar_file(dir, 1, "TOP")); }),
              "frames/000001/lidar_TOP.bin: file not found");
}

TEST(SequenceIoBadInput, MissingCamera) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  std::filesystem::remove(frame_folder(dir, 0) / "FRONT_LEFT.png");
              }),
              "frames/000000/FRONT_LEFT.png: file not found");
}

TEST(SequenceIoBadInput, ImageOfTheWrongSize) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  core::Image8 image{32, 48, 3, std::vector<std::uint8_t>(32 * 48 * 3, 7)};
                  write_image8(frame_folder(dir, 1) / "FRONT.png", image);
              }),
              "frames/000001/FRONT.png: image is 32x48, sequence.json says FRONT is 64x48");
}

TEST(SequenceIoBadInput, CorruptImage) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  const auto path = frame_folder(dir, 0) / "FRONT.png";
                  std::vector<std::uint8_t> bytes = read_file_bytes(path);
                  bytes.resize(bytes.size() / 2);
                  write_file_atomic(path, bytes);
              }),
              // Found by the chunk walk before libpng sees it (libpng would print its own
              // stderr line beside zopp's one).
              "frames/000000/FRONT.png: truncated PNG (a chunk runs past the end of the file)");
}

TEST(SequenceIoBadInput, TruncatedJpeg) {
    EXPECT_EQ(error_of([](const auto& dir) {
                  const auto png = frame_folder(dir, 0) / "FRONT.png";
                  const core::Image8 image = read_image8(png);
                  std::filesystem::remove(png);
                  const auto jpg = frame_folder(dir, 0) / "FRONT.jpg";
                  write_image8(jpg, image);
                  std::vector<std::uint8_t> bytes = read_file_bytes(jpg);
                  bytes.resize(bytes.size() - 40);
                  write_file_atomic(jpg, bytes);
              }),
              "frames/000000/FRONT.jpg: truncated JPEG (no end-of-image marker)");
}

TEST(SequenceIoBadInput, NotAFolder) {
    test::TempDir dir;
    EXPECT_THROW((void)SequenceReader(dir / "nope"), InputError);
}

}  // namespace
}  // namespace zopp::io
