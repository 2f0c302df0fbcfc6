// SPDX-License-Identifier: MIT
// The KITTI object reader on a fixture written here in the public layout (calib/, velodyne/,
// image_2/, label_2/), with a calibration of the kind KITTI ships (P2 with a baseline term,
// R0_rect, Tr_velo_to_cam). The checks go through KITTI's own projection,
// x = P2 * R0_rect * Tr_velo_to_cam * X, computed here independently.
#include <cmath>
#include <cstdio>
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

// Values in the style of KITTI object calib files (7 significant digits).
const char* kCalib =
    "P0: 7.215377e+02 0.000000e+00 6.095593e+02 0.000000e+00 0.000000e+00 7.215377e+02 "
    "1.728540e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "P1: 7.215377e+02 0.000000e+00 6.095593e+02 -3.875744e+02 0.000000e+00 7.215377e+02 "
    "1.728540e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "P2: 7.215377e+02 0.000000e+00 6.095593e+02 4.485728e+01 0.000000e+00 7.215377e+02 "
    "1.728540e+02 2.163791e-01 0.000000e+00 0.000000e+00 1.000000e+00 2.745884e-03\n"
    "P3: 7.215377e+02 0.000000e+00 6.095593e+02 -3.395242e+02 0.000000e+00 7.215377e+02 "
    "1.728540e+02 2.199936e+00 0.000000e+00 0.000000e+00 1.000000e+00 2.729905e-03\n"
    "R0_rect: 9.999239e-01 9.837760e-03 -7.445048e-03 -9.869795e-03 9.999421e-01 "
    "-4.278459e-03 7.402527e-03 4.351614e-03 9.999631e-01\n"
    "Tr_velo_to_cam: 7.533745e-03 -9.999714e-01 -6.166020e-04 -4.069766e-03 1.480249e-02 "
    "7.280733e-04 -9.998902e-01 -7.631618e-02 9.998621e-01 7.523790e-03 1.480755e-02 "
    "-2.717806e-01\n"
    "Tr_imu_to_velo: 9.999976e-01 7.553071e-04 -2.035826e-03 -8.086759e-01 -7.854027e-04 "
    "9.998898e-01 -1.482298e-02 3.195559e-01 2.024406e-03 1.482454e-02 9.998881e-01 "
    "-7.997231e-01\n";

struct Calib {
    Eigen::Matrix<double, 3, 4> P2;
    Eigen::Matrix4d R0 = Eigen::Matrix4d::Identity();
    Eigen::Matrix4d Tr = Eigen::Matrix4d::Identity();
};

Calib parse_fixture() {
    Calib c;
    const double p2[12] = {7.215377e+02,
                           0,
                           6.095593e+02,
                           4.485728e+01,
                           0,
                           7.215377e+02,
                           1.728540e+02,
                           2.163791e-01,
                           0,
                           0,
                           1,
                           2.745884e-03};
    const double r0[9] = {9.999239e-01,  9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01,
                          -4.278459e-03, 7.402527e-03, 4.351614e-03,  9.999631e-01};
    const double tr[12] = {7.533745e-03, -9.999714e-01, -6.166020e-04, -4.069766e-03,
                           1.480249e-02, 7.280733e-04,  -9.998902e-01, -7.631618e-02,
                           9.998621e-01, 7.523790e-03,  1.480755e-02,  -2.717806e-01};
    for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 4; ++k)
            c.P2(r, k) = p2[r * 4 + k];
        for (int k = 0; k < 3; ++k)
            c.R0(r, k) = r0[r * 3 + k];
        for (int k = 0; k < 4; ++k)
            c.Tr(r, k) = tr[r * 4 + k];
    }
    return c;
}

Eigen::Vector2d kitti_project(const Calib& c, const Eigen::Vector3d& p_rect) {
    const Eigen::Vector3d x = c.P2 * p_rect.homogeneous();
    return x.head<2>() / x.z();
}

// A car 15 m ahead, slightly right, facing forward (rotation_y = -pi/2), a pedestrian to the
// left facing right (rotation_y = 0), and a DontCare region.
struct Object {
    const char* type;
    double h, w, l;
    Eigen::Vector3d bottom_rect;
    double rotation_y;
};
const std::vector<Object> kObjects = {
    {"Car", 1.5, 1.6, 3.9, {1.5, 1.6, 15.0}, -std::numbers::pi / 2},
    {"Pedestrian", 1.8, 0.6, 0.8, {-4.0, 1.7, 9.0}, 0.0},
};

void write_fixture(const std::filesystem::path& root, std::size_t* points_in_car) {
    const Calib c = parse_fixture();
    io::write_text_atomic(root / "calib" / "000007.txt", kCalib);
    std::string labels;
    char line[256];
    for (const Object& o : kObjects) {
        std::snprintf(line, sizeof(line),
                      "%s 0.00 0 0.00 100.00 100.00 200.00 200.00 %.2f %.2f %.2f %.2f %.2f %.2f "
                      "%.2f\n",
                      o.type, o.h, o.w, o.l, o.bottom_rect.x(), o.bottom_rect.y(),
                      o.bottom_rect.z(), o.rotation_y);
        labels += line;
    }
    labels += "DontCare -1 -1 -10 500.0 150.0 540.0 180.0 -1 -1 -1 -1000 -1000 -1000 -10\n";
    io::write_text_atomic(root / "label_2" / "000007.txt", labels);
    // Points on a grid inside the car (in rectified camera coordinates, then into the Velodyne
    // frame with the inverse of R0_rect * Tr_velo_to_cam), plus a few far away.
    const Eigen::Matrix4d velo_from_rect = (c.R0 * c.Tr).inverse();
    std::vector<float> values;
    const Object& car = kObjects[0];
    *points_in_car = 0;
    for (int i = -2; i <= 2; ++i) {
        for (int j = 1; j <= 3; ++j) {
            for (int k = -2; k <= 2; ++k) {
                // Car faces +z in the camera: length along z, width along x, height up (-y).
                const Eigen::Vector3d p_rect =
                    car.bottom_rect + Eigen::Vector3d(i * 0.3, -j * 0.35, k * 0.7);
                const Eigen::Vector4d p_velo = velo_from_rect * p_rect.homogeneous();
                values.insert(values.end(),
                              {static_cast<float>(p_velo.x()), static_cast<float>(p_velo.y()),
                               static_cast<float>(p_velo.z()), 0.5F});
                ++*points_in_car;
            }
        }
    }
    values.insert(values.end(), {40.0F, 10.0F, -1.5F, 0.1F, 5.0F, -20.0F, 0.0F, 0.2F});
    io::write_file_atomic(
        root / "velodyne" / "000007.bin",
        {reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(float)});
    core::Image8 image{1242, 375, 3, std::vector<std::uint8_t>(1242 * 375 * 3, 90)};
    io::write_image8(root / "image_2" / "000007.png", image);
}

TEST(KittiConvert, OneSequencePerFrameWithBottomCentreBoxes) {
    test::TempDir dir;
    std::size_t points_in_car = 0;
    write_fixture(dir / "training", &points_in_car);
    io::convert_dataset("kitti", dir / "training", dir / "out");
    const std::filesystem::path seq = dir / "out" / "000007";
    const io::SequenceReader sequence(seq);
    ASSERT_EQ(sequence.info().cameras.size(), 1U);
    const core::CameraSensor& camera = sequence.info().cameras[0];
    EXPECT_EQ(camera.model.width_px(), 1242);
    EXPECT_EQ(sequence.read_lidar(0, 0).size(), points_in_car + 2);

    const Calib c = parse_fixture();
    const Eigen::Matrix4d velo_from_rect = (c.R0 * c.Tr).inverse();
    const std::vector<core::Track> tracks = io::read_boxes(seq / "gt" / "boxes.json", 1);
    ASSERT_EQ(tracks.size(), 2U);  // DontCare dropped
    double max_error_px = 0.0;
    for (std::size_t i = 0; i < 2; ++i) {
        const Object& o = kObjects[i];
        const core::Box3& box = tracks[i].boxes[0].box;
        EXPECT_NEAR(box.size.x(), o.l, 1e-9);
        EXPECT_NEAR(box.size.y(), o.w, 1e-9);
        EXPECT_NEAR(box.size.z(), o.h, 1e-9);
        // The label's location is the bottom centre: the box's bottom face passes through it.
        const Eigen::Vector3d bottom_velo =
            (velo_from_rect * o.bottom_rect.homogeneous()).head<3>() + Eigen::Vector3d(0, 0, 1.73);
        EXPECT_NEAR(box.center.z() - box.size.z() / 2.0, bottom_velo.z(), 1e-3);
        EXPECT_NEAR(box.center.x(), bottom_velo.x(), 0.05);
        // Centre and bottom centre project where KITTI's P2 * R0_rect puts them.
        for (const Eigen::Vector3d& p_rect :
             {Eigen::Vector3d(o.bottom_rect - Eigen::Vector3d(0, o.h / 2, 0)), o.bottom_rect}) {
            const Eigen::Vector3d p_velo = (velo_from_rect * p_rect.homogeneous()).head<3>();
            const Eigen::Vector3d p_vehicle = p_velo + Eigen::Vector3d(0, 0, 1.73);
            const auto pixel = camera.model.project(camera.T_vehicle_camera.inverse() * p_vehicle);
            ASSERT_TRUE(pixel);
            max_error_px = std::max(max_error_px, (*pixel - kitti_project(c, p_rect)).norm());
        }
    }
    std::printf("[ measure  ] kitti: max reprojection difference to P2*R0_rect: %.2e px\n",
                max_error_px);
    EXPECT_LT(max_error_px, 0.01);
    // rotation_y = -pi/2 faces the camera's +z: forward, heading 0 in the vehicle frame;
    // rotation_y = 0 faces the camera's +x: to the right, heading -pi/2.
    EXPECT_NEAR(tracks[0].boxes[0].box.heading_rad, 0.0, 0.02);
    EXPECT_NEAR(tracks[1].boxes[0].box.heading_rad, -std::numbers::pi / 2, 0.02);
    EXPECT_EQ(tracks[0].class_id, core::ClassId::kCar);
    EXPECT_EQ(tracks[0].boxes[0].num_points, points_in_car);
    EXPECT_EQ(tracks[0].boxes[0].difficulty, 1);
    const std::string status = std::to_string(
        std::system((std::string(ZOPP_EXE) + " info " + seq.string() + " >/dev/null").c_str()));
    EXPECT_EQ(status, "0");
}

// KITTI has boxes, no point labels: gt/points/ holds the class and track of the box each point
// lies in. Known answers: the fixture's car grid (all inside the car), the two far points, plus
// points added here at the pedestrian's centre, just inside the car's front face and just outside
// it (0.05 m either side of l/2 along the car's length).
TEST(KittiConvert, PointLabelsFromTheBoxes) {
    test::TempDir dir;
    std::size_t points_in_car = 0;
    write_fixture(dir / "training", &points_in_car);
    const Calib c = parse_fixture();
    const Eigen::Matrix4d velo_from_rect = (c.R0 * c.Tr).inverse();
    const Object& car = kObjects[0];
    const Object& pedestrian = kObjects[1];
    const std::vector<Eigen::Vector3d> extra_rect = {
        pedestrian.bottom_rect - Eigen::Vector3d(0, pedestrian.h / 2, 0),
        car.bottom_rect + Eigen::Vector3d(0, -car.h / 2, car.l / 2 - 0.05),
        car.bottom_rect + Eigen::Vector3d(0, -car.h / 2, car.l / 2 + 0.05)};
    const std::filesystem::path scan = dir / "training" / "velodyne" / "000007.bin";
    std::vector<std::uint8_t> bytes = io::read_file_bytes(scan);
    for (const Eigen::Vector3d& p_rect : extra_rect) {
        const Eigen::Vector4d p = velo_from_rect * p_rect.homogeneous();
        const float v[4] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                            static_cast<float>(p.z()), 0.3F};
        const auto* raw = reinterpret_cast<const std::uint8_t*>(v);
        bytes.insert(bytes.end(), raw, raw + sizeof(v));
    }
    io::write_file_atomic(scan, bytes);
    io::convert_dataset("kitti", dir / "training", dir / "out");

    const std::filesystem::path seq = dir / "out" / "000007";
    const std::size_t n = points_in_car + 2 + extra_rect.size();
    const std::vector<core::PointLabel> labels =
        io::read_point_labels(seq / "gt" / "points" / "000000.bin", n);
    const auto car_id = static_cast<std::uint16_t>(core::ClassId::kCar);
    for (std::size_t p = 0; p < points_in_car; ++p) {
        EXPECT_EQ(labels[p].class_id, car_id) << "point " << p;
        EXPECT_EQ(labels[p].instance_id, 1U) << "point " << p;
    }
    for (std::size_t p = points_in_car; p < points_in_car + 2; ++p) {  // far away
        EXPECT_EQ(labels[p].class_id, 0U);
        EXPECT_EQ(labels[p].instance_id, 0U);
    }
    const std::size_t e = points_in_car + 2;
    EXPECT_EQ(labels[e].class_id, static_cast<std::uint16_t>(core::ClassId::kPedestrian));
    EXPECT_EQ(labels[e].instance_id, 2U);
    EXPECT_EQ(labels[e + 1].class_id, car_id);
    EXPECT_EQ(labels[e + 1].instance_id, 1U);
    EXPECT_EQ(labels[e + 2].class_id, 0U);
    EXPECT_EQ(labels[e + 2].instance_id, 0U);
    EXPECT_EQ(io::read_gt_point_labels(seq), io::kPointLabelsFromBoxes);
    // The boxes' point counts agree with the labels.
    const std::vector<core::Track> tracks = io::read_boxes(seq / "gt" / "boxes.json", 1);
    EXPECT_EQ(tracks[0].boxes[0].num_points, points_in_car + 1);
    EXPECT_EQ(tracks[1].boxes[0].num_points, 1U);
}

// Without label_2/ there are no boxes: neither gt/points/ nor the gt_point_labels field.
TEST(KittiConvert, NoLabelsNoPointLabels) {
    test::TempDir dir;
    std::size_t n = 0;
    write_fixture(dir / "testing", &n);
    std::filesystem::remove_all(dir / "testing" / "label_2");
    io::convert_dataset("kitti", dir / "testing", dir / "out");
    const std::filesystem::path seq = dir / "out" / "000007";
    EXPECT_FALSE(std::filesystem::exists(seq / "gt" / "points"));
    EXPECT_EQ(io::read_gt_point_labels(seq), "");
}

TEST(KittiConvert, MissingCalibrationIsAClearError) {
    test::TempDir dir;
    std::size_t n = 0;
    write_fixture(dir / "training", &n);
    io::write_text_atomic(dir / "training" / "calib" / "000007.txt", "P2: 1 2 3\n");
    try {
        io::convert_dataset("kitti", dir / "training", dir / "out");
        FAIL();
    } catch (const io::InputError& error) {
        EXPECT_NE(std::string(error.what()).find("000007.txt"), std::string::npos);
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace zopp
