// SPDX-License-Identifier: MIT
// The generic importer on a rig folder written here: rig.json with two LiDARs and a camera (its
// rotation printed to 4 digits, as people type them), poses.csv out of time order, and frames with
// a binary PLY, a .bin and an ascii PCD (holding a NaN point) and a JPEG. Known answers: points
// moved by T_vehicle_lidar, poses from the quaternions, images unchanged; and every kind of bad
// input is one line naming its file.
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/core/image.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp {
namespace {

// T_vehicle_top: 1.8 m up, yawed 90 degrees; T_vehicle_front: 3.5 m forward, 0.5 m up.
// The camera: OpenCV axes (x_cv = -y, y_cv = -z, z_cv = x of the vehicle), pitched down ~5 deg,
// printed to 4 digits (orthonormal to ~1e-4: snapped).
const char* kRig = R"({
  "format": "zopp-rig/1",
  "name": "my-van",
  "lidars": [
    {"name": "top", "T_vehicle_lidar": [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 1.8], [0, 0, 0, 1]]},
    {"name": "front", "T_vehicle_lidar": [[1, 0, 0, 3.5], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}
  ],
  "cameras": [
    {"name": "cam_front", "width": 64, "height": 48, "K": [50, 50, 32, 24],
     "distortion": {"model": "radtan", "coefficients": [-0.1, 0.01, 0, 0, 0]},
     "T_vehicle_camera": [[0, -0.0872, 0.9962, 2.0], [-1, 0, 0, 0], [0, -0.9962, -0.0872, 1.5],
                          [0, 0, 0, 1]]}
  ]
})";

void write_floats(const std::filesystem::path& path,
                  const std::string& header,
                  const std::vector<float>& values) {
    std::vector<std::uint8_t> bytes(header.begin(), header.end());
    const auto* raw = reinterpret_cast<const std::uint8_t*>(values.data());
    bytes.insert(bytes.end(), raw, raw + values.size() * sizeof(float));
    io::write_file_atomic(path, bytes);
}

void write_rig(const std::filesystem::path& root) {
    io::write_text_atomic(root / "rig.json", kRig);
    // Rows out of time order: frame "b" (t = 100.1) comes after "a" (t = 100.0). Frame b's pose:
    // yaw 90 degrees, at (10, 20, 0.5).
    const double s = std::sin(std::numbers::pi / 4);
    io::write_text_atomic(root / "poses.csv",
                          "frame,timestamp_s,x,y,z,qw,qx,qy,qz\n"
                          "b,100.1,10,20,0.5," +
                              std::to_string(s) + ",0,0," + std::to_string(s) +
                              "\n"
                              "a,100.0,0,0,0,1,0,0,0\n");
    const core::Image8 image{64, 48, 3, std::vector<std::uint8_t>(64 * 48 * 3, 120)};
    for (const char* frame : {"a", "b"}) {
        const std::filesystem::path folder = root / "frames" / frame;
        io::write_image8(folder / "cam_front.jpg", image);
        io::write_text_atomic(folder / "front.pcd",
                              "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                              "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
                              "5 0 0 0.5\nnan nan nan 0\n6 1 -0.5 0.25\n");
    }
    // "top": a binary PLY in frame a (x, y, z doubles, intensity float, an extra property), a
    // KITTI-style .bin in frame b.
    std::string ply =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
        "property double y\nproperty double z\nproperty float intensity\nproperty uchar ring\n"
        "end_header\n";
    std::vector<std::uint8_t> bytes(ply.begin(), ply.end());
    for (const auto& [x, y, z, i] : {std::array<double, 4>{10, 0, -1, 7}, {0, 4, 0, 9}}) {
        for (const double v : {x, y, z}) {
            const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
            bytes.insert(bytes.end(), b, b + 8);
        }
        const auto intensity = static_cast<float>(i);
        const auto* b = reinterpret_cast<const std::uint8_t*>(&intensity);
        bytes.insert(bytes.end(), b, b + 4);
        bytes.push_back(3);
    }
    io::write_file_atomic(root / "frames" / "a" / "top.ply", bytes);
    write_floats(root / "frames" / "b" / "top.bin", "", {1, 2, 3, 4, 5, 6, 7, 8});
}

TEST(GenericConvert, RigPosesPointsAndImages) {
    test::TempDir dir;
    write_rig(dir / "rig");
    const io::ConvertReport report = io::convert_dataset("generic", dir / "rig", dir / "out");
    ASSERT_EQ(report.notes.size(), 1U);
    EXPECT_NE(report.notes[0].find("2 non-finite points"), std::string::npos) << report.notes[0];
    EXPECT_NE(report.notes[0].find("2 point files"), std::string::npos) << report.notes[0];

    const io::SequenceReader sequence(dir / "out");
    EXPECT_EQ(sequence.info().name, "my-van");
    ASSERT_EQ(sequence.frame_count(), 2U);
    EXPECT_NEAR(sequence.info().frame_rate_hz, 10.0, 1e-9);  // from the timestamps
    ASSERT_EQ(sequence.info().lidars.size(), 2U);
    ASSERT_EQ(sequence.info().cameras.size(), 1U);
    const core::CameraSensor& camera = sequence.info().cameras[0];
    EXPECT_EQ(camera.model.distortion().model, core::DistortionModel::kRadialTangential);
    const Eigen::Matrix3d R = camera.T_vehicle_camera.rotation();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R(0, 2), 0.9962, 1e-3);

    // Poses in time order: a (identity), then b.
    EXPECT_DOUBLE_EQ(sequence.poses()[0].timestamp_s, 100.0);
    EXPECT_TRUE(sequence.poses()[0].T_world_vehicle.is_approx(core::SE3()));
    EXPECT_DOUBLE_EQ(sequence.poses()[1].timestamp_s, 100.1);
    EXPECT_NEAR(sequence.poses()[1].T_world_vehicle.yaw_rad(), std::numbers::pi / 2, 1e-6);
    EXPECT_TRUE(
        sequence.poses()[1].T_world_vehicle.translation().isApprox(Eigen::Vector3d(10, 20, 0.5)));

    // top: yawed 90 degrees and 1.8 m up, so lidar (10, 0, -1) is vehicle (0, 10, 0.8).
    const core::PointCloud top_a = sequence.read_lidar(0, 0);
    ASSERT_EQ(top_a.size(), 2U);
    EXPECT_TRUE(top_a.xyz(0).isApprox(Eigen::Vector3f(0, 10, 0.8F)));
    EXPECT_FLOAT_EQ(top_a.points[0].intensity, 7);
    EXPECT_TRUE(top_a.xyz(1).isApprox(Eigen::Vector3f(-4, 0, 1.8F)));
    const core::PointCloud top_b = sequence.read_lidar(1, 0);
    ASSERT_EQ(top_b.size(), 2U);
    EXPECT_TRUE(top_b.xyz(1).isApprox(Eigen::Vector3f(-6, 5, 8.8F)));
    // front: NaN point dropped; (5, 0, 0) is (8.5, 0, 0.5).
    const core::PointCloud front = sequence.read_lidar(1, 1);
    ASSERT_EQ(front.size(), 2U);
    EXPECT_TRUE(front.xyz(0).isApprox(Eigen::Vector3f(8.5F, 0, 0.5F)));

    // The JPEG is copied as it is.
    EXPECT_EQ(io::read_file_bytes(io::camera_file(dir / "out", 1, "cam_front")),
              io::read_file_bytes(dir / "rig" / "frames" / "b" / "cam_front.jpg"));
    const std::string status = std::to_string(std::system(
        (std::string(ZOPP_EXE) + " info " + (dir / "out").string() + " >/dev/null").c_str()));
    EXPECT_EQ(status, "0");
}

// Truth boxes in the vehicle frame (frames numbered in time order: a = 0, b = 1): a car around
// top's first point of frame a, vehicle (0, 10, 0.8); a pedestrian turned 90 degrees (its 0.8 m
// length along y) around front's first point, vehicle (8.5, 0, 0.5), in both frames. front's
// second point (9.5, 1, 0) lies 1 m beside it, outside.
const char* kBoxes = R"({"format": "zopp-boxes/1", "tracks": [
  {"id": 4, "class": "car", "motion": "static", "boxes": [
    {"frame": 0, "center": [0, 10, 0.8], "size": [4, 2, 1.5], "heading": 0, "score": 1,
     "num_points": 0}]},
  {"id": 9, "class": "pedestrian", "motion": "static", "boxes": [
    {"frame": 0, "center": [8.5, 0, 0.5], "size": [0.8, 0.6, 1.8], "heading": 1.5707963,
     "score": 1, "num_points": 0},
    {"frame": 1, "center": [8.5, 0, 0.5], "size": [0.8, 0.6, 1.8], "heading": 1.5707963,
     "score": 1, "num_points": 0}]}]})";

// With boxes.json: gt/boxes.json, and gt/points/ from the boxes (points in sequence.json's LiDAR
// order: top's, then front's), and sequence.json says so.
TEST(GenericConvert, PointLabelsFromTruthBoxes) {
    test::TempDir dir;
    write_rig(dir / "rig");
    io::write_text_atomic(dir / "rig" / "boxes.json", kBoxes);
    (void)io::convert_dataset("generic", dir / "rig", dir / "out");
    EXPECT_EQ(io::read_gt_point_labels(dir / "out"), io::kPointLabelsFromBoxes);
    const auto car = static_cast<std::uint16_t>(core::ClassId::kCar);
    const auto ped = static_cast<std::uint16_t>(core::ClassId::kPedestrian);
    // {class, instance} per point: top 0, top 1, front 0, front 1.
    const std::vector<std::vector<std::pair<std::uint16_t, std::uint32_t>>> expected = {
        {{car, 4}, {0, 0}, {ped, 9}, {0, 0}}, {{0, 0}, {0, 0}, {ped, 9}, {0, 0}}};
    for (std::size_t f = 0; f < 2; ++f) {
        SCOPED_TRACE(f);
        const std::vector<core::PointLabel> labels =
            io::read_point_labels(dir / "out" / "gt" / "points" / (io::frame_stem(f) + ".bin"), 4);
        for (std::size_t p = 0; p < 4; ++p) {
            EXPECT_EQ(labels[p].class_id, expected[f][p].first) << "point " << p;
            EXPECT_EQ(labels[p].instance_id, expected[f][p].second) << "point " << p;
        }
    }
    // Ids kept; num_points counted from the points (every LiDAR), whatever the input said.
    const std::vector<core::Track> tracks = io::read_boxes(dir / "out" / "gt" / "boxes.json", 2);
    ASSERT_EQ(tracks.size(), 2U);
    EXPECT_EQ(tracks[0].id, 4U);
    EXPECT_EQ(tracks[0].boxes[0].num_points, 1U);
    EXPECT_EQ(tracks[1].boxes[1].num_points, 1U);
    // Without boxes.json: no gt/, and no gt_point_labels.
    write_rig(dir / "plain");
    (void)io::convert_dataset("generic", dir / "plain", dir / "out_plain");
    EXPECT_FALSE(std::filesystem::exists(dir / "out_plain" / "gt"));
    EXPECT_EQ(io::read_gt_point_labels(dir / "out_plain"), "");
}

// Converts the rig after change(), expecting one InputError line holding file and problem.
template <typename Change>
void expect_error(Change change, const std::string& file, const std::string& problem) {
    test::TempDir dir;
    write_rig(dir / "rig");
    change(dir / "rig");
    try {
        (void)io::convert_dataset("generic", dir / "rig", dir / "out");
        FAIL() << "no error";
    } catch (const io::InputError& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find(file), std::string::npos) << what;
        EXPECT_NE(what.find(problem), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

std::string rig_with(const std::string& from, const std::string& to) {
    std::string rig = kRig;
    const std::size_t at = rig.find(from);
    EXPECT_NE(at, std::string::npos);
    return rig.replace(at, from.size(), to);
}

TEST(GenericConvert, BadInputIsOneLineNamingTheFile) {
    expect_error([](const auto& root) { std::filesystem::remove(root / "frames/b/cam_front.jpg"); },
                 "frames/b", "no image for camera \"cam_front\"");
    expect_error([](const auto& root) { std::filesystem::remove(root / "frames/a/front.pcd"); },
                 "frames/a", "no point file for LiDAR \"front\"");
    expect_error(
        [](const auto& root) {
            io::write_image8(root / "frames/a/cam_front.jpg",
                             core::Image8{32, 48, 3, std::vector<std::uint8_t>(32 * 48 * 3, 1)});
        },
        "frames/a/cam_front.jpg", "is 32x48, rig.json says 64x48");
    expect_error(
        [](const auto& root) {
            io::write_text_atomic(root / "rig.json",
                                  rig_with("[0, -0.0872, 0.9962", "[0, -0.1, 0.9962"));
        },
        "rig.json", "cameras[0].T_vehicle_camera: not a rigid transform");
    expect_error(
        [](const auto& root) {
            io::write_text_atomic(root / "rig.json", rig_with("\"K\": [50,", "\"K\": [-50,"));
        },
        "rig.json", "focal lengths fx, fy must be positive");
    expect_error(
        [](const auto& root) {
            std::vector<std::uint8_t> b = io::read_file_bytes(root / "frames/a/top.ply");
            b.resize(b.size() - 4);
            io::write_file_atomic(root / "frames/a/top.ply", b);
        },
        "frames/a/top.ply", "truncated");
    expect_error(
        [](const auto& root) {
            io::write_text_atomic(root / "poses.csv",
                                  "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,0,0,0,0,1,0,0,0\n");
        },
        "frames/b", "no row in poses.csv");
    expect_error(
        [](const auto& root) {
            io::write_text_atomic(root / "poses.csv",
                                  "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,0,0,0,0,1,0,0,0\n"
                                  "b,1,0,0,0,2,0,0,0\n");
        },
        "poses.csv", "row 3: qw, qx, qy, qz is not a unit quaternion");
    // A frame name is a folder name, never a path: "../frames/b" leads to the real folder b, and
    // is still refused (a name like "../../x" must not reach outside frames/).
    expect_error(
        [](const auto& root) {
            io::write_text_atomic(root / "poses.csv",
                                  "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,0,0,0,0,1,0,0,0\n"
                                  "../frames/b,1,0,0,0,1,0,0,0\n");
        },
        "poses.csv", "row 3: frame \"../frames/b\" has no folder frames/../frames/b/");
    expect_error(
        [](const auto& root) {
            std::string boxes = kBoxes;
            boxes.replace(boxes.find("\"frame\": 1"), 10, "\"frame\": 2");
            io::write_text_atomic(root / "boxes.json", boxes);
        },
        "boxes.json", "frame 2 beyond");
}

}  // namespace
}  // namespace zopp
