// SPDX-License-Identifier: MIT
// The Waymo reader: CRC-32C, the TFRecord container, range images to points on a record built
// here, and the public one-frame sample (cameras, calibration, labels, panoptic masks).
#include "zopp/io/waymo/waymo_convert.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "waymo_test_util.hpp"
#include "zopp/core/camera.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/io/waymo/crc32c.hpp"
#include "zopp/io/waymo/tfrecord.hpp"

namespace zopp {
namespace {

namespace wire = zopp::waymo_wire;
using io::waymo::append_tfrecord;

const std::filesystem::path kSample =
    std::filesystem::path(ZOPP_SHARED_DATA) / "waymo" / "pvps_one_frame";

std::span<const std::uint8_t> as_bytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Crc32c, StandardCheckValue) {
    const std::string check = "123456789";
    EXPECT_EQ(io::waymo::crc32c(as_bytes(check)), 0xE3069283U);
    EXPECT_EQ(io::waymo::crc32c({}), 0U);
    // RFC 3720 (iSCSI) B.4: 32 bytes of zeros.
    const std::vector<std::uint8_t> zeros(32, 0);
    EXPECT_EQ(io::waymo::crc32c(zeros), 0x8A9136AAU);
}

TEST(TfRecord, RoundTripAndErrorsNameTheRecord) {
    std::vector<std::uint8_t> file;
    append_tfrecord(file, as_bytes("first"));
    append_tfrecord(file, as_bytes("second record"));
    const auto records = io::waymo::split_tfrecords("f.tfrecord", file);
    ASSERT_EQ(records.size(), 2U);
    EXPECT_EQ(std::string(records[1].begin(), records[1].end()), "second record");

    std::vector<std::uint8_t> flipped = file;
    flipped[file.size() - 8] ^= 0x01;  // inside record 1's data
    try {
        (void)io::waymo::split_tfrecords("f.tfrecord", flipped);
        FAIL() << "a flipped byte must be detected";
    } catch (const io::InputError& error) {
        EXPECT_NE(std::string(error.what()).find("record 1"), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("CRC"), std::string::npos) << error.what();
    }
    std::vector<std::uint8_t> length_flipped = file;
    length_flipped[0] ^= 0x04;
    EXPECT_THROW((void)io::waymo::split_tfrecords("f", length_flipped), io::InputError);
    for (const std::size_t cut : {1UL, 5UL, 20UL}) {
        const std::vector<std::uint8_t> truncated(file.begin(),
                                                  file.end() - static_cast<long>(cut));
        try {
            (void)io::waymo::split_tfrecords("f.tfrecord", truncated);
            FAIL() << "truncation by " << cut << " bytes must be detected";
        } catch (const io::InputError& error) {
            EXPECT_NE(std::string(error.what()).find("record 1"), std::string::npos)
                << error.what();
            EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos)
                << error.what();
        }
    }
}

// A laser whose extrinsic is a yaw of yaw_rad and a translation.
// The direction of a range-image cell in the vehicle frame: for a laser whose extrinsic is a pure
// yaw, the column's vehicle azimuth is ((W - c - 0.5) / W * 2 - 1) * pi whatever the yaw.
Eigen::Vector3d cell_direction(int col, int width, double inclination) {
    const double azimuth = ((width - col - 0.5) / width * 2.0 - 1.0) * std::numbers::pi;
    return {std::cos(azimuth) * std::cos(inclination), std::sin(azimuth) * std::cos(inclination),
            std::sin(inclination)};
}

wire::Frame synthetic_frame(bool pixel_pose) {
    wire::Frame frame;
    frame.mutable_context()->set_name("synthetic_segment");
    frame.set_timestamp_micros(1'000'000);
    const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    test::set_matrix(frame.mutable_pose(), identity);
    // TOP: per-beam inclinations (ascending), yawed 90 degrees, 2 m up and 1 m forward.
    test::add_laser_calibration(frame.mutable_context(), 1, std::numbers::pi / 2, 1.0, 0.0, 2.0,
                                {-0.2, -0.1, 0.0, 0.1}, 0.0, 0.0);
    // FRONT: uniform inclinations over [-0.3, 0.3] in 3 rows, no rotation.
    test::add_laser_calibration(frame.mutable_context(), 2, 0.0, 3.0, 0.0, 0.5, {}, -0.3, 0.3);

    wire::Laser* top = frame.add_lasers();
    top->set_laser(1);
    std::vector<float> ri(4 * 4 * 4, -1.0F);
    auto set_cell = [](std::vector<float>& image, int width, int row, int col, float range,
                       float intensity) {
        const auto i = static_cast<std::size_t>((row * width + col) * 4);
        image[i] = range;
        image[i + 1] = intensity;
        image[i + 2] = 0.0F;
        image[i + 3] = 0.0F;
    };
    // Row 1 is ascending index 2 (inclination 0); column 1 of 4 is azimuth +45 degrees: a range
    // of sqrt(2) lands at (1, 1, 0) from the sensor, (2, 1, 2) in the vehicle frame.
    set_cell(ri, 4, 1, 1, static_cast<float>(std::sqrt(2.0)), 0.25F);
    set_cell(ri, 4, 0, 0, 10.0F, 0.5F);
    set_cell(ri, 4, 3, 2, 5.0F, 0.75F);
    top->mutable_ri_return1()->set_range_image_compressed(test::compressed_tensor(4, 4, 4, ri));
    std::vector<float> ri2(4 * 4 * 4, 0.0F);
    set_cell(ri2, 4, 2, 3, 20.0F, 0.125F);
    top->mutable_ri_return2()->set_range_image_compressed(test::compressed_tensor(4, 4, 4, ri2));
    if (pixel_pose) {
        // Every cell captured while the vehicle stood 0.5 m ahead of the frame pose.
        std::vector<float> pose(4 * 4 * 6, 0.0F);
        for (std::size_t i = 0; i < 16; ++i)
            pose[i * 6 + 3] = 0.5F;
        top->mutable_ri_return1()->set_range_image_pose_compressed(
            test::compressed_tensor(4, 4, 6, pose));
    }
    wire::Laser* front = frame.add_lasers();
    front->set_laser(2);
    std::vector<float> rf(3 * 2 * 4, 0.0F);
    set_cell(rf, 2, 0, 0, 4.0F, 1.0F);  // top row: the highest uniform bin centre, +0.2 rad
    front->mutable_ri_return1()->set_range_image_compressed(test::compressed_tensor(3, 2, 4, rf));
    return frame;
}

void write_records(const std::filesystem::path& path, const std::vector<wire::Frame>& frames) {
    std::vector<std::uint8_t> file;
    for (const wire::Frame& frame : frames) {
        const std::string bytes = frame.SerializeAsString();
        append_tfrecord(file, as_bytes(bytes));
    }
    io::write_file_atomic(path, file);
}

void expect_point(const core::PointXYZI& p, const Eigen::Vector3d& expected, float intensity) {
    EXPECT_NEAR(p.x, expected.x(), 1e-4);
    EXPECT_NEAR(p.y, expected.y(), 1e-4);
    EXPECT_NEAR(p.z, expected.z(), 1e-4);
    EXPECT_FLOAT_EQ(p.intensity, intensity);
}

TEST(WaymoConvert, RangeImagesBecomePointsAtTheirKnownPositions) {
    test::TempDir dir;
    wire::Frame second = synthetic_frame(false);
    second.set_timestamp_micros(1'100'000);
    write_records(dir / "seg.tfrecord", {synthetic_frame(false), second});
    io::convert_dataset("waymo", dir / "seg.tfrecord", dir / "out");

    const io::SequenceReader sequence(dir / "out");
    ASSERT_EQ(sequence.frame_count(), 2U);
    ASSERT_EQ(sequence.info().lidars.size(), 2U);
    EXPECT_EQ(sequence.info().lidars[0].name, "TOP");
    EXPECT_EQ(sequence.info().lidars[1].name, "FRONT");
    EXPECT_NEAR(sequence.poses()[1].timestamp_s - sequence.poses()[0].timestamp_s, 0.1, 1e-9);
    // The beam table: TOP's calibrated inclinations in degrees; FRONT has only a range.
    const std::vector<double>& table = sequence.info().lidars[0].beam_elevations_deg;
    ASSERT_EQ(table.size(), 4U);
    for (std::size_t k = 0; k < 4; ++k)
        EXPECT_NEAR(table[k], (-0.2 + 0.1 * static_cast<double>(k)) * 180.0 / std::numbers::pi,
                    1e-9);
    EXPECT_TRUE(sequence.info().lidars[1].beam_elevations_deg.empty());

    const core::PointCloud top = sequence.read_lidar(0, 0);
    ASSERT_EQ(top.size(), 4U);  // 3 first returns, then 1 second return, row-major order
    const Eigen::Vector3d t_top(1.0, 0.0, 2.0);
    // Row 0 = the highest beam (0.1 rad), row 3 the lowest (-0.2 rad).
    expect_point(top.points[0], t_top + 10.0 * cell_direction(0, 4, 0.1), 0.5F);
    expect_point(top.points[1], {2.0, 1.0, 2.0}, 0.25F);
    expect_point(top.points[2], t_top + 5.0 * cell_direction(2, 4, -0.2), 0.75F);
    expect_point(top.points[3], t_top + 20.0 * cell_direction(3, 4, -0.1), 0.125F);
    const core::PointCloud front = sequence.read_lidar(0, 1);
    ASSERT_EQ(front.size(), 1U);
    // Uniform bins over [-0.3, 0.3] in 3 rows have centres -0.2, 0, 0.2; row 0 is the top one.
    expect_point(front.points[0], Eigen::Vector3d(3.0, 0.0, 0.5) + 4.0 * cell_direction(0, 2, 0.2),
                 1.0F);
}

TEST(WaymoConvert, PerPixelPosesCorrectTheSweepMotion) {
    test::TempDir dir;
    write_records(dir / "seg.tfrecord", {synthetic_frame(true)});
    io::convert_dataset("waymo", dir / "seg.tfrecord", dir / "out");
    const core::PointCloud top = io::read_lidar_file(io::lidar_file(dir / "out", 0, "TOP"));
    ASSERT_EQ(top.size(), 4U);
    // The second return uses the first return's poses too.
    expect_point(top.points[1], {2.5, 1.0, 2.0}, 0.25F);
    EXPECT_NEAR(top.points[3].x, 1.5 + 20.0 * cell_direction(3, 4, -0.1).x(), 1e-4);
}

// Per-cell poses with a rotation: the cell pose and the frame pose compose as
// T_world_frame^-1 * T_world_cell, so equal poses change nothing, and a cell pose turned by 90
// degrees about z (frame pose identity) turns the point by 90 degrees.
TEST(WaymoConvert, PerPixelPoseRotationsCompose) {
    auto with_pose = [](double yaw, double x, bool frame_too) {
        wire::Frame frame = synthetic_frame(false);
        std::vector<float> pose(4 * 4 * 6, 0.0F);
        for (std::size_t i = 0; i < 16; ++i) {
            pose[i * 6 + 2] = static_cast<float>(yaw);
            pose[i * 6 + 3] = static_cast<float>(x);
        }
        frame.mutable_lasers(0)->mutable_ri_return1()->set_range_image_pose_compressed(
            test::compressed_tensor(4, 4, 6, pose));
        if (frame_too) {
            const double c = std::cos(static_cast<float>(yaw));
            const double s = std::sin(static_cast<float>(yaw));
            const double m[16] = {c, -s, 0, static_cast<float>(x), s, c, 0, 0, 0, 0, 1, 0, 0,
                                  0, 0,  1};
            test::set_matrix(frame.mutable_pose(), m);
        }
        return frame;
    };
    test::TempDir dir;
    write_records(dir / "a.tfrecord", {with_pose(std::numbers::pi / 2, 0.0, false)});
    io::convert_dataset("waymo", dir / "a.tfrecord", dir / "a");
    const core::PointCloud a = io::read_lidar_file(io::lidar_file(dir / "a", 0, "TOP"));
    expect_point(a.points[1], {-1.0, 2.0, 2.0}, 0.25F);  // Rz(90) * (2, 1, 2)
    write_records(dir / "b.tfrecord", {with_pose(0.7, 12.0, true)});
    io::convert_dataset("waymo", dir / "b.tfrecord", dir / "b");
    const core::PointCloud b = io::read_lidar_file(io::lidar_file(dir / "b", 0, "TOP"));
    expect_point(b.points[1], {2.0, 1.0, 2.0}, 0.25F);
}

// A range image of a few hundred KB of zlib that inflates to 80 MB (a "zlib bomb"): refused at
// the limit, not parsed into 20 million floats. The raw message is built by hand (field 1,
// packed floats, all zero) so that the test does not build the floats either.
TEST(WaymoConvert, ARangeImageThatInflatesWithoutEndIsRefused) {
    const std::size_t bytes = 80U << 20;
    std::string raw = "\x0a";                // field 1, length-delimited
    for (std::size_t n = bytes;; n >>= 7) {  // varint length
        raw += static_cast<char>((n & 0x7F) | (n >= 0x80 ? 0x80 : 0));
        if (n < 0x80) break;
    }
    raw.resize(raw.size() + bytes, '\0');
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    std::string compressed(size, '\0');
    compress2(reinterpret_cast<Bytef*>(compressed.data()), &size,
              reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()), 1);
    compressed.resize(size);
    wire::Frame frame = synthetic_frame(false);
    frame.mutable_lasers(0)->mutable_ri_return1()->set_range_image_compressed(compressed);
    test::TempDir dir;
    write_records(dir / "bomb.tfrecord", {frame});
    try {
        io::convert_dataset("waymo", dir / "bomb.tfrecord", dir / "out");
        FAIL();
    } catch (const io::InputError& error) {
        EXPECT_NE(std::string(error.what()).find("inflates to more than 64 MiB"), std::string::npos)
            << error.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(WaymoConvert, ARecordThatIsNotAFrameIsNamed) {
    test::TempDir dir;
    std::vector<std::uint8_t> file;
    const std::string frame = synthetic_frame(false).SerializeAsString();
    append_tfrecord(file, as_bytes(frame));
    append_tfrecord(file, as_bytes(std::string("\xff\xff\xff\xff garbage", 12)));
    io::write_file_atomic(dir / "bad.tfrecord", file);
    try {
        io::convert_dataset("waymo", dir / "bad.tfrecord", dir / "out");
        FAIL();
    } catch (const io::InputError& error) {
        EXPECT_NE(std::string(error.what()).find("record 1: not a Waymo Frame"), std::string::npos)
            << error.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(WaymoConvert, ReportsProgressToTheEnd) {
    test::TempDir dir;
    wire::Frame second = synthetic_frame(false);
    second.set_timestamp_micros(1'100'000);
    write_records(dir / "seg.tfrecord", {synthetic_frame(false), second});
    std::vector<double> reported;
    io::convert_dataset("waymo", dir / "seg.tfrecord", dir / "out",
                        [&](double fraction) { reported.push_back(fraction); });
    ASSERT_EQ(reported.size(), 2U);
    EXPECT_GT(reported[0], 0.0);
    EXPECT_LT(reported[0], 1.0);
    EXPECT_DOUBLE_EQ(reported[1], 1.0);
}

TEST(WaymoConvert, CorruptRecordsFailWithTheRecordIndexAndLeaveNothing) {
    test::TempDir dir;
    wire::Frame second = synthetic_frame(false);
    second.set_timestamp_micros(1'100'000);
    write_records(dir / "seg.tfrecord", {synthetic_frame(false), second});
    std::vector<std::uint8_t> bytes = io::read_file_bytes(dir / "seg.tfrecord");
    std::vector<std::uint8_t> flipped = bytes;
    flipped[bytes.size() - 30] ^= 0x20;
    io::write_file_atomic(dir / "flipped.tfrecord", flipped);
    try {
        io::convert_dataset("waymo", dir / "flipped.tfrecord", dir / "out");
        FAIL() << "expected an InputError";
    } catch (const io::InputError& error) {
        EXPECT_NE(std::string(error.what()).find("flipped.tfrecord"), std::string::npos);
        EXPECT_NE(std::string(error.what()).find("record 1"), std::string::npos) << error.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    // No staging folder is left beside the output either.
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
        EXPECT_EQ(entry.path().filename().string().find(".out.converting"), std::string::npos);
    }

    const std::vector<std::uint8_t> truncated(bytes.begin(), bytes.end() - 7);
    io::write_file_atomic(dir / "truncated.tfrecord", truncated);
    const std::string command = std::string(ZOPP_EXE) + " convert --from waymo " +
                                (dir / "truncated.tfrecord").string() + " --out " +
                                (dir / "out").string() + " 2>" + (dir / "err.txt").string();
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string err = io::read_file_text(dir / "err.txt");
    EXPECT_NE(err.find("record 1"), std::string::npos) << err;
    EXPECT_NE(err.find("truncated"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(WaymoConvert, RefusesANonEmptyOutput) {
    test::TempDir dir;
    write_records(dir / "seg.tfrecord", {synthetic_frame(false)});
    io::write_text_atomic(dir / "out" / "keep.txt", "mine");
    EXPECT_THROW(io::convert_dataset("waymo", dir / "seg.tfrecord", dir / "out"), io::InputError);
    EXPECT_EQ(io::read_file_text(dir / "out" / "keep.txt"), "mine");
}

// The frame of the conversion benchmark (bench/convert_bench.cpp, issue 9): one frame with 5
// lasers and ~170k points and 5 small JPEGs converts to exactly the points its range images hold.
TEST(WaymoConvert, BenchmarkFrameConvertsToItsPoints) {
    test::TempDir dir;
    std::size_t expected = 0;
    const wire::Frame frame = test::waymo_bench_frame(expected);
    write_records(dir / "bench.tfrecord", {frame});
    io::convert_dataset("waymo", dir / "bench.tfrecord", dir / "out");
    std::size_t points = 0;
    for (const char* name : {"TOP", "FRONT", "SIDE_LEFT", "SIDE_RIGHT", "REAR"}) {
        points += io::read_lidar_file(io::lidar_file(dir / "out", 0, name)).size();
    }
    EXPECT_GT(expected, 150000U);
    EXPECT_EQ(points, expected);
}

// ---- the public sample -----------------------------------------------------------------------

class WaymoSample : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!std::filesystem::exists(kSample / "pvps_data_one_frame.tfrecord")) {
            GTEST_SKIP() << "the Waymo sample is absent (" << kSample.string()
                         << "): see ../shared/data/SOURCES.md";
        }
    }
};

TEST_F(WaymoSample, ConvertsCamerasCalibrationsAndLabels) {
    test::TempDir dir;
    io::convert_dataset("waymo", kSample / "pvps_data_one_frame.tfrecord", dir / "seq");
    const io::SequenceReader sequence(dir / "seq");
    const core::SequenceInfo& info = sequence.info();
    EXPECT_EQ(info.name, "1024360143612057520_3580_000_3600_000");
    EXPECT_EQ(info.frame_count, 1U);
    EXPECT_TRUE(info.lidars.empty()) << "the sample has no range images";
    ASSERT_EQ(info.cameras.size(), 5U);
    const std::vector<std::string> names = {"FRONT", "FRONT_LEFT", "FRONT_RIGHT", "SIDE_LEFT",
                                            "SIDE_RIGHT"};
    for (std::size_t c = 0; c < 5; ++c) {
        EXPECT_EQ(info.cameras[c].name, names[c]);
        EXPECT_EQ(info.cameras[c].model.width_px(), 1920);
        EXPECT_EQ(info.cameras[c].model.height_px(), c < 3 ? 1280 : 886);
        // JPEG bytes are copied unchanged.
        EXPECT_EQ(io::read_file_bytes(io::camera_file(dir / "seq", 0, names[c])),
                  io::read_file_bytes(kSample / "derived" / "images" / (names[c] + ".jpg")));
        (void)sequence.read_image(0, c);  // decodes, and matches the calibrated size
    }
    // OpenCV axes: FRONT's optical axis (+z) points along the vehicle's +x, image right (+x)
    // along the vehicle's -y, image down (+y) along -z.
    const Eigen::Matrix3d R = info.cameras[0].T_vehicle_camera.rotation();
    EXPECT_GT(R.col(2).x(), 0.999);
    EXPECT_LT(R.col(0).y(), -0.999);
    EXPECT_LT(R.col(1).z(), -0.999);
    // SIDE_LEFT looks to the left (+y).
    EXPECT_GT(info.cameras[3].T_vehicle_camera.rotation().col(2).y(), 0.9);

    const std::vector<core::Track> tracks = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 1);
    ASSERT_EQ(tracks.size(), 75U);
    std::size_t level2 = 0;
    std::size_t vehicles = 0;
    for (const core::Track& track : tracks) {
        level2 += track.boxes[0].difficulty == 2 ? 1U : 0U;
        vehicles += track.class_id == core::ClassId::kCar ? 1U : 0U;
    }
    EXPECT_EQ(level2, 15U);
    EXPECT_EQ(vehicles, 37U);
    // laser_labels[0]: a sign with 46 points, centre (-25.85, -10.85, 2.35), heading -0.216.
    EXPECT_EQ(tracks[0].class_id, core::ClassId::kSign);
    EXPECT_EQ(tracks[0].boxes[0].num_points, 46U);
    EXPECT_NEAR(tracks[0].boxes[0].box.center.x(), -25.852690630985308, 1e-9);
    EXPECT_NEAR(tracks[0].boxes[0].box.size.x(), 0.12923822353497522, 1e-9);  // length
    EXPECT_NEAR(tracks[0].boxes[0].box.heading_rad, -0.21582798044719897, 1e-12);

    const std::string status = std::to_string(std::system(
        (std::string(ZOPP_EXE) + " info " + (dir / "seq").string() + " >/dev/null").c_str()));
    EXPECT_EQ(status, "0");
}

// The FRONT box centres, projected with the converted calibration, land on the centres of the
// projected_lidar_labels (the label's 3D box projected by Waymo). SOURCES.md measured a 2.3 px
// median without distortion.
TEST_F(WaymoSample, FrontBoxCentresProjectOntoTheProjectedLabels) {
    test::TempDir dir;
    const std::filesystem::path record = kSample / "pvps_data_one_frame.tfrecord";
    io::convert_dataset("waymo", record, dir / "seq");
    const core::SequenceInfo info = io::read_sequence_info(dir / "seq");
    const std::vector<core::Track> tracks = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 1);

    // The projected labels and the laser label ids, read from the record itself.
    const std::vector<std::uint8_t> bytes = io::read_file_bytes(record);
    const auto records = io::waymo::split_tfrecords(record, bytes);
    wire::Frame frame;
    ASSERT_TRUE(frame.ParseFromArray(records[0].data(), static_cast<int>(records[0].size())));
    std::map<std::string, std::uint32_t> track_of_id;  // track ids follow laser_labels order
    for (int i = 0; i < frame.laser_labels_size(); ++i) {
        track_of_id[frame.laser_labels(i).id()] = static_cast<std::uint32_t>(i + 1);
    }
    const core::CameraSensor& front = info.cameras[0];
    const core::PinholeCamera undistorted(front.model.width_px(), front.model.height_px(),
                                          front.model.intrinsics());
    std::vector<double> errors_px;
    std::vector<double> errors_undistorted_px;
    for (const wire::CameraLabels& labels : frame.projected_lidar_labels()) {
        if (labels.camera() != 1) continue;
        for (const wire::Label& label : labels.labels()) {
            const std::string id = label.id().substr(0, label.id().rfind("_FRONT"));
            const auto track = track_of_id.find(id);
            ASSERT_NE(track, track_of_id.end()) << label.id();
            const Eigen::Vector3d centre = tracks[track->second - 1].boxes[0].box.center;
            const Eigen::Vector3d p_camera = front.T_vehicle_camera.inverse() * centre;
            const Eigen::Vector2d target(label.box().center_x(), label.box().center_y());
            // Labels clamped at the image border have a shifted centre: keep those well inside.
            if (label.box().center_x() - label.box().length() / 2 < 1 ||
                label.box().center_x() + label.box().length() / 2 > 1919 ||
                label.box().center_y() - label.box().width() / 2 < 1 ||
                label.box().center_y() + label.box().width() / 2 > 1279) {
                continue;
            }
            const auto pixel = front.model.project(p_camera);
            const auto pixel_u = undistorted.project(p_camera);
            ASSERT_TRUE(pixel && pixel_u) << label.id();
            errors_px.push_back((*pixel - target).norm());
            errors_undistorted_px.push_back((*pixel_u - target).norm());
        }
    }
    ASSERT_GE(errors_px.size(), 5U);
    auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    const double med = median(errors_px);
    const double med_u = median(errors_undistorted_px);
    std::printf(
        "[ measure  ] FRONT: %zu labels, median centre error %.2f px (distorted), %.2f px "
        "(undistorted)\n",
        errors_px.size(), med, med_u);
    EXPECT_LT(med, 5.0);
    EXPECT_LT(med_u, 5.0);
}

TEST_F(WaymoSample, PanopticLabelsBecomeZoppMasks) {
    test::TempDir dir;
    io::convert_dataset("waymo", kSample / "pvps_data_one_frame.tfrecord", dir / "seq");
    for (const char* camera : {"FRONT", "SIDE_LEFT"}) {
        const io::Image16 panoptic = io::read_png16(kSample / "derived" / "camera_panoptic" /
                                                    (std::string(camera) + "_panoptic_label.png"));
        const std::filesystem::path folder = dir / "seq" / "gt" / "masks" / camera;
        const core::Image8 semantic = io::read_image8(folder / "000000_semantic.png", true);
        const io::Image16 instances = io::read_png16(folder / "000000.png");
        ASSERT_EQ(semantic.width_px, panoptic.width_px);
        ASSERT_EQ(semantic.height_px, panoptic.height_px);
        ASSERT_EQ(instances.pixels.size(), panoptic.pixels.size());
        std::size_t mismatches = 0;
        std::size_t instance_pixels = 0;
        std::size_t road = 0;
        for (std::size_t i = 0; i < panoptic.pixels.size(); ++i) {
            const core::ClassId expected =
                io::waymo::class_of_camera_segmentation(panoptic.pixels[i] / 1000);
            mismatches += semantic.pixels[i] != static_cast<std::uint8_t>(expected) ? 1U : 0U;
            instance_pixels += instances.pixels[i] != 0 ? 1U : 0U;
            road += expected == core::ClassId::kRoad ? 1U : 0U;
            if (instances.pixels[i] != 0) {
                ASSERT_TRUE(core::is_thing(expected));
                ASSERT_NE(panoptic.pixels[i] % 1000, 0);
            }
        }
        EXPECT_EQ(mismatches, 0U) << camera;
        EXPECT_GT(instance_pixels, 1000U) << camera;
        EXPECT_GT(road, panoptic.pixels.size() / 100) << camera;
    }
    EXPECT_TRUE(std::filesystem::exists(dir / "seq" / "gt" / "masks" / "tracks.json"));
}

}  // namespace
}  // namespace zopp
