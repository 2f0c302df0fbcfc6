// SPDX-License-Identifier: MIT
// One box at a known pose, exported to every format, read back by a reader independent of the
// writer (zopp's KITTI and nuScenes readers, Python protobuf for Waymo, plain JSON / XML / binary
// parsing against each format's specification for the others), must give the same 8 corners
// within 1e-4 m.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/core/box.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/export/export.hpp"
#include "zopp/io/export/kitti_camera.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp {
namespace {

namespace fs = std::filesystem;
using Corners = std::array<Eigen::Vector3d, 8>;

constexpr std::size_t kFrame = 1;
constexpr std::uint32_t kTrack = 7;

// The box: in front of the FRONT camera, turned, with an odd size so that l, w, h swaps show.
core::Box3 known_box() {
    core::Box3 box;
    box.center = {14.25, -2.5, 0.85};
    box.size = {4.6, 1.9, 1.7};
    box.heading_rad = 0.7;
    return box;
}

Corners corners_of(const Eigen::Vector3d& c, const Eigen::Vector3d& lwh, double yaw) {
    core::Box3 box;
    box.center = c;
    box.size = lwh;
    box.heading_rad = yaw;
    return core::box_corners(box);
}

Corners to_world(const Corners& vehicle, const core::SE3& T_world_vehicle) {
    Corners out;
    for (std::size_t i = 0; i < 8; ++i)
        out[i] = T_world_vehicle * vehicle[i];
    return out;
}

// {"x", "y", "z"} of a JSON object.
Eigen::Vector3d xyz(const io::Json& j) {
    return {j["x"].get<double>(), j["y"].get<double>(), j["z"].get<double>()};
}

void expect_corners(const Corners& expected, const Corners& actual, const std::string& format) {
    double worst = 0.0;
    for (std::size_t i = 0; i < 8; ++i)
        worst = std::max(worst, (expected[i] - actual[i]).norm());
    EXPECT_LT(worst, 1e-4) << format << ": corners differ by " << worst << " m";
}

// A sequence of 3 frames with one track (one box in frame 1) and per-point labels, exported to
// every format once for the whole suite.
class ExportCorners : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir();
        test::write_test_sequence(*dir_ / "seq", 3);
        core::Track track;
        track.id = kTrack;
        track.class_id = core::ClassId::kCar;
        track.motion = core::MotionState::kDynamic;
        track.boxes.push_back({kFrame, known_box(), 0.875, 12, 0});
        io::write_boxes(*dir_ / "run" / "boxes.json", {track});
        const io::SequenceReader reader(*dir_ / "seq");
        for (std::size_t f = 0; f < 3; ++f) {
            std::vector<core::PointLabel> labels(reader.read_lidar(f, 0).size());
            for (std::size_t i = 0; i < labels.size(); ++i) {
                labels[i].class_id = static_cast<std::uint16_t>(i % core::kNumClasses);
                labels[i].instance_id = i % 5 == 0 ? kTrack : 0;
            }
            io::write_point_labels(*dir_ / "run" / "points" / (io::frame_stem(f) + ".bin"), labels);
        }
        run_ =
            new io::exports::ExportRun(io::exports::load_export_run(*dir_ / "run", *dir_ / "seq"));
        io::exports::export_run(*run_, {"all"}, {}, *dir_ / "out");
    }
    static void TearDownTestSuite() {
        delete run_;
        delete dir_;
    }
    void SetUp() override {
        expected_ = core::box_corners(known_box());
        T_world_vehicle_ = run_->poses[kFrame].T_world_vehicle;
    }

    [[nodiscard]] static fs::path out(const std::string& format) { return *dir_ / "out" / format; }

    static test::TempDir* dir_;
    static io::exports::ExportRun* run_;
    Corners expected_;
    core::SE3 T_world_vehicle_;
};
test::TempDir* ExportCorners::dir_ = nullptr;
io::exports::ExportRun* ExportCorners::run_ = nullptr;

core::Box3 only_box(const fs::path& boxes_json, std::size_t frame) {
    const std::vector<core::Track> tracks = io::read_boxes(boxes_json);
    EXPECT_EQ(tracks.size(), 1U);
    for (const core::Track& t : tracks)
        for (const core::TrackBox& b : t.boxes)
            if (b.frame == frame) return b.box;
    ADD_FAILURE() << boxes_json << ": no box in frame " << frame;
    return {};
}

TEST_F(ExportCorners, KittiObjectReadBackByZoppsKittiReader) {
    io::convert_dataset("kitti", out("kitti") / "training", *dir_ / "k");
    const core::Box3 box = only_box(*dir_ / "k" / "000001" / "gt" / "boxes.json", 0);
    expect_corners(expected_, core::box_corners(box), "kitti");
    EXPECT_FALSE(fs::exists(*dir_ / "k" / "000000" / "gt" / "boxes.json") &&
                 !io::read_boxes(*dir_ / "k" / "000000" / "gt" / "boxes.json").empty());
}

TEST_F(ExportCorners, KittiTrackingReadBackByZoppsKittiReader) {
    io::convert_dataset("kitti", out("kitti-tracking") / "training", *dir_ / "kt");
    const core::Box3 box = only_box(*dir_ / "kt" / "0000" / "gt" / "boxes.json", kFrame);
    expect_corners(expected_, core::box_corners(box), "kitti-tracking");
    // The poses come back too (relative to frame 0, as KITTI's oxts are).
    const io::SequenceReader back(*dir_ / "kt" / "0000");
    const core::SE3 expected = run_->poses[0].T_world_vehicle.inverse() * T_world_vehicle_;
    EXPECT_TRUE(back.poses()[kFrame].T_world_vehicle.is_approx(expected, 1e-6));
}

TEST_F(ExportCorners, KittiLabelLineHasAlphaAnd2dBox) {
    std::ifstream file(out("kitti") / "training" / "label_2" / "000001.txt");
    std::string type;
    double truncated, occluded, alpha, left, top, right, bottom;
    file >> type >> truncated >> occluded >> alpha >> left >> top >> right >> bottom;
    EXPECT_EQ(type, "Car");
    // The FRONT camera (64 x 48 px) sees the box: a 2D box inside the image.
    EXPECT_GT(right, left);
    EXPECT_GT(bottom, top);
    EXPECT_GE(left, 0.0);
    EXPECT_LE(right, 63.0);
    // alpha = rotation_y - atan2(x, z) of the centre in camera 2.
    const core::CameraSensor& camera = run_->info.cameras[0];
    const Eigen::Vector3d c = camera.T_vehicle_camera.inverse() * known_box().center;
    double h, w, l, x, y, z, ry;
    file >> h >> w >> l >> x >> y >> z >> ry;
    EXPECT_NEAR(std::remainder(alpha - (ry - std::atan2(c.x(), c.z())), 2 * std::numbers::pi), 0.0,
                1e-5);
    EXPECT_NEAR(l, 4.6, 1e-6);
    EXPECT_NEAR(w, 1.9, 1e-6);
    EXPECT_NEAR(h, 1.7, 1e-6);
}

TEST_F(ExportCorners, KittiKeepsBoxesOutsideTheCamera) {
    // A box behind the car: no camera sees it, it is written with a 0 0 0 0 2D box.
    const io::exports::KittiCamera camera = io::exports::kitti_camera(*run_, "");
    core::Box3 behind = known_box();
    behind.center.x() = -15.0;
    const io::exports::KittiObject object = io::exports::kitti_object(behind, camera);
    EXPECT_FALSE(object.in_view);
    EXPECT_EQ(object.right, 0.0);
    EXPECT_EQ(object.truncated, 1.0);
}

TEST_F(ExportCorners, NuscenesResultJsonInTheGlobalFrame) {
    for (const char* file : {"results_detection.json", "results_tracking.json"}) {
        const io::Json doc = io::load_json_file(out("nuscenes") / file, "");
        ASSERT_EQ(doc["results"].size(), 3U) << "every sample token present";
        const std::string token = io::exports::sample_token(run_->info.name, kFrame);
        ASSERT_EQ(doc["results"][token].size(), 1U);
        const io::Json& b = doc["results"][token][0];
        const auto t = b["translation"].get<std::vector<double>>();
        const auto wlh = b["size"].get<std::vector<double>>();
        const auto q = b["rotation"].get<std::vector<double>>();  // w, x, y, z
        const Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
        const Eigen::Vector3d forward = rotation * Eigen::Vector3d::UnitX();
        const Corners world = corners_of({t[0], t[1], t[2]}, {wlh[1], wlh[0], wlh[2]},
                                         std::atan2(forward.y(), forward.x()));
        // The test drive's poses turn about z only, so the upright world box is exact.
        expect_corners(to_world(expected_, T_world_vehicle_), world, file);
        EXPECT_EQ(b.value("sample_token", ""), token);
        EXPECT_EQ(b["velocity"].size(), 2U);
    }
    const io::Json det = io::load_json_file(out("nuscenes") / "results_detection.json", "");
    const io::Json& b = det["results"][io::exports::sample_token(run_->info.name, kFrame)][0];
    EXPECT_EQ(b["detection_name"], "car");
    EXPECT_EQ(b["attribute_name"], "vehicle.stopped");  // dynamic track, one box: no velocity
    EXPECT_TRUE(det["meta"]["use_lidar"].get<bool>());
}

TEST_F(ExportCorners, NuscenesMmdet3dInfoReadBackByZoppsNuscenesReader) {
    io::convert_dataset("nuscenes", out("nuscenes") / "mmdet3d", *dir_ / "n");
    const core::Box3 box = only_box(*dir_ / "n" / "gt" / "boxes.json", kFrame);
    expect_corners(expected_, core::box_corners(box), "nuscenes mmdet3d info");
}

TEST_F(ExportCorners, WaymoObjectsReadByPythonProtobuf) {
    if (!fs::exists("/usr/bin/python3") ||
        std::system("/usr/bin/python3 -c 'import google.protobuf' 2>/dev/null") != 0 ||
        std::system("protoc --version >/dev/null 2>&1") != 0) {
        GTEST_SKIP() << "needs /usr/bin/python3 with python3-protobuf and protoc";
    }
    // The test's own compile of the .proto, then Python reads the .bin with it.
    const fs::path py = *dir_ / "py";
    fs::create_directories(py);
    const std::string proto_root = std::string(ZOPP_SOURCE_DIR) + "/src";
    ASSERT_EQ(std::system(("protoc --python_out=" + py.string() + " -I " + proto_root + " " +
                           proto_root + "/zopp/io/export/waymo_objects.proto")
                              .c_str()),
              0);
    io::write_text_atomic(
        py / "read.py",
        "import sys, json\n"
        "sys.path.insert(0, sys.argv[1])\n"
        "from zopp.io.export import waymo_objects_pb2 as m\n"
        "o = m.Objects()\n"
        "o.ParseFromString(open(sys.argv[2], 'rb').read())\n"
        "assert m.DESCRIPTOR.package == 'waymo.open_dataset'\n"
        "out = [dict(context=x.context_name, ts=x.frame_timestamp_micros, score=x.score,\n"
        "            type=x.object.type, id=x.object.id, b=[x.object.box.center_x, "
        "x.object.box.center_y,\n"
        "            x.object.box.center_z, x.object.box.length, x.object.box.width,\n"
        "            x.object.box.height, x.object.box.heading]) for x in o.objects]\n"
        "print(json.dumps(out))\n");
    const fs::path result = *dir_ / "waymo.json";
    ASSERT_EQ(std::system(("/usr/bin/python3 " + (py / "read.py").string() + " " + py.string() +
                           " " + (out("waymo") / "objects.bin").string() + " > " + result.string())
                              .c_str()),
              0);
    const io::Json objects = io::load_json_file(result, "");
    ASSERT_EQ(objects.size(), 1U);
    const auto b = objects[0]["b"].get<std::vector<double>>();
    expect_corners(expected_, corners_of({b[0], b[1], b[2]}, {b[3], b[4], b[5]}, b[6]), "waymo");
    EXPECT_EQ(objects[0]["context"], "test_drive");
    EXPECT_EQ(objects[0]["ts"].get<long long>(),
              std::llround(run_->poses[kFrame].timestamp_s * 1e6));
    EXPECT_EQ(objects[0]["type"], 1);  // TYPE_VEHICLE
    EXPECT_EQ(objects[0]["id"], "7");
    EXPECT_NEAR(objects[0]["score"].get<double>(), 0.875, 1e-6);
}

TEST_F(ExportCorners, OpenPcdetLabels) {
    std::ifstream file(out("openpcdet") / "labels" / "000001.txt");
    double x, y, z, dx, dy, dz, yaw;
    std::string name;
    file >> x >> y >> z >> dx >> dy >> dz >> yaw >> name;
    expect_corners(expected_, corners_of({x, y, z}, {dx, dy, dz}, yaw), "openpcdet");
    EXPECT_EQ(name, "car");
    // Points: a (N, 4) float32 .npy of the frame's points.
    const std::vector<std::uint8_t> npy =
        io::read_file_bytes(out("openpcdet") / "points" / "000001.npy");
    const std::string header(npy.begin(), npy.begin() + 128);
    EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos);
    const std::size_t n = run_->read_points(kFrame).size();
    EXPECT_NE(header.find("(" + std::to_string(n) + ", 4)"), std::string::npos) << header;
    EXPECT_TRUE(fs::exists(out("openpcdet") / "ImageSets" / "train.txt"));
}

TEST_F(ExportCorners, OpenLabelCuboid) {
    const io::Json doc = io::load_json_file(out("openlabel") / "openlabel.json", "")["openlabel"];
    EXPECT_EQ(doc["metadata"]["schema_version"], "1.0.0");
    const io::Json& data = doc["frames"]["1"]["objects"]["7"]["object_data"]["cuboid"][0];
    EXPECT_EQ(data["coordinate_system"], "vehicle-iso8855");
    EXPECT_TRUE(doc["coordinate_systems"].contains("vehicle-iso8855"));
    EXPECT_TRUE(doc["streams"].contains("FRONT"));
    const auto v = data["val"].get<std::vector<double>>();  // x y z qx qy qz qw sx sy sz
    ASSERT_EQ(v.size(), 10U);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    const Eigen::Vector3d forward = q * Eigen::Vector3d::UnitX();
    expect_corners(
        expected_,
        corners_of({v[0], v[1], v[2]}, {v[7], v[8], v[9]}, std::atan2(forward.y(), forward.x())),
        "openlabel");
    EXPECT_EQ(doc["objects"]["7"]["type"], "car");
}

TEST_F(ExportCorners, Xtreme1Result) {
    const io::Json doc = io::load_json_file(out("xtreme1") / "result" / "000001.json", "");
    const io::Json& o = doc["objects"][0];
    EXPECT_EQ(o["type"], "3D_BOX");
    EXPECT_EQ(o["trackName"], "7");
    const io::Json& c = o["contour"];
    expect_corners(
        expected_,
        corners_of(xyz(c["center3D"]), xyz(c["size3D"]), c["rotation3D"]["z"].get<double>()),
        "xtreme1");
}

TEST_F(ExportCorners, SegmentsCuboidInTheWorldFrame) {
    const io::Json doc = io::load_json_file(out("segments") / "label.json", "");
    ASSERT_EQ(doc["frames"].size(), 3U);
    const io::Json& a = doc["frames"][kFrame]["annotations"][0];
    EXPECT_EQ(a["track_id"], kTrack);
    const Corners world =
        corners_of(xyz(a["position"]), xyz(a["dimensions"]), a["yaw"].get<double>());
    expect_corners(to_world(expected_, T_world_vehicle_), world, "segments");
}

// <tag>value</tag> values in document order.
std::vector<double> xml_values(const std::string& xml, const std::string& tag) {
    std::vector<double> values;
    const std::regex pattern("<" + tag + ">([^<]*)</" + tag + ">");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), pattern);
         it != std::sregex_iterator(); ++it)
        values.push_back(std::stod((*it)[1].str()));
    return values;
}

TEST_F(ExportCorners, CvatKittiRawTracklet) {
    const std::string xml = io::read_file_text(out("cvat") / "tracklet_labels.xml");
    EXPECT_NE(xml.find("<objectType>Car</objectType>"), std::string::npos);
    EXPECT_EQ(xml_values(xml, "first_frame"), std::vector<double>{1.0});
    const double h = xml_values(xml, "h")[0], w = xml_values(xml, "w")[0],
                 l = xml_values(xml, "l")[0];
    const double tx = xml_values(xml, "tx")[0], ty = xml_values(xml, "ty")[0],
                 tz = xml_values(xml, "tz")[0];
    const double rz = xml_values(xml, "rz")[0];
    // KITTI raw: (tx, ty, tz) is the bottom centre in the Velodyne frame, 1.73 m above zopp's.
    expect_corners(expected_, corners_of({tx, ty, tz + h / 2 + 1.73}, {l, w, h}, rz), "cvat");
}

TEST_F(ExportCorners, McapSceneUpdateCube) {
    // Only the cube here; McapRecords below checks the container.
    const std::vector<std::uint8_t> bytes = io::read_file_bytes(out("mcap") / "run.mcap");
    const std::string text(bytes.begin(), bytes.end());
    const std::size_t at = text.find("\"cubes\":[{");
    ASSERT_NE(at, std::string::npos);
    const std::size_t start = text.rfind("{\"deletions\"", at);
    const io::Json scene =
        io::Json::parse(text.substr(start, text.find("\x05", at) - start), nullptr, false, false);
    ASSERT_FALSE(scene.is_discarded());
    const io::Json& cube = scene["entities"][0]["cubes"][0];
    const io::Json& p = cube["pose"]["position"];
    const io::Json& o = cube["pose"]["orientation"];
    const Eigen::Quaterniond q(o["w"].get<double>(), o["x"].get<double>(), o["y"].get<double>(),
                               o["z"].get<double>());
    const Eigen::Vector3d forward = q * Eigen::Vector3d::UnitX();
    expect_corners(expected_,
                   corners_of(xyz(p), xyz(cube["size"]), std::atan2(forward.y(), forward.x())),
                   "mcap");
}

TEST_F(ExportCorners, PerPointLabels) {
    const std::vector<core::PointLabel> labels =
        io::read_point_labels(*dir_ / "run" / "points" / "000001.bin");
    const std::vector<std::uint8_t> raw =
        io::read_file_bytes(out("semantickitti") / "sequences" / "00" / "labels" / "000001.label");
    ASSERT_EQ(raw.size(), labels.size() * 4);
    std::vector<std::uint32_t> values(labels.size());
    std::memcpy(values.data(), raw.data(), raw.size());
    for (std::size_t i = 0; i < labels.size(); ++i) {
        EXPECT_EQ(values[i] >> 16, labels[i].instance_id);  // instance in the high 16 bits
        if (labels[i].class_id == static_cast<std::uint16_t>(core::ClassId::kCar)) {
            EXPECT_EQ(values[i] & 0xFFFF, 10U);  // SemanticKITTI car (the box does not move)
        }
        if (labels[i].class_id == static_cast<std::uint16_t>(core::ClassId::kRoad)) {
            EXPECT_EQ(values[i] & 0xFFFF, 40U);
        }
    }
    const std::vector<std::uint8_t> seg =
        io::read_file_bytes(out("lidarseg") / "lidarseg" /
                            (io::exports::sample_token(run_->info.name, 1) + "_lidarseg.bin"));
    ASSERT_EQ(seg.size(), labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i].class_id == static_cast<std::uint16_t>(core::ClassId::kCar)) {
            EXPECT_EQ(seg[i], 17);
        }
        if (labels[i].class_id == static_cast<std::uint16_t>(core::ClassId::kBarrier)) {
            EXPECT_EQ(seg[i], 9);
        }
    }
    // SemanticKITTI's scans: the frame's points in the Velodyne frame (1.73 m above zopp's).
    const std::vector<std::uint8_t> scan =
        io::read_file_bytes(out("semantickitti") / "sequences" / "00" / "velodyne" / "000001.bin");
    const core::PointCloud cloud = run_->read_points(1);
    ASSERT_EQ(scan.size(), cloud.size() * 16);
    float z = 0.0F;
    std::memcpy(&z, scan.data() + 8, 4);
    EXPECT_NEAR(z, cloud.points[0].z - 1.73F, 1e-5);
}

}  // namespace
}  // namespace zopp
