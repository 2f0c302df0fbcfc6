// SPDX-License-Identifier: MIT
// The KITTI tracking layout on a fixture written here (training/ with calib/<seq>.txt,
// velodyne/<seq>/, image_02/<seq>/, label_02/<seq>.txt, oxts/<seq>.txt): two sequences of three
// frames, a straight drive east (sequence 0000) and north (0001) at 1 m per frame. Known answers
// are computed here independently: KITTI's projection x = P2 * R_rect * Tr_velo_cam * X, and the
// ego displacement along the drive.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/run_zopp.hpp"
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

// Tracking-layout keys: P0..P3 with a colon, R_rect, Tr_velo_cam and Tr_imu_velo without.
const char* kCalib =
    "P0: 7.215377e+02 0.000000e+00 6.095593e+02 0.000000e+00 0.000000e+00 7.215377e+02 "
    "1.728540e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "P1: 7.215377e+02 0.000000e+00 6.095593e+02 -3.875744e+02 0.000000e+00 7.215377e+02 "
    "1.728540e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "P2: 7.215377e+02 0.000000e+00 6.095593e+02 4.485728e+01 0.000000e+00 7.215377e+02 "
    "1.728540e+02 2.163791e-01 0.000000e+00 0.000000e+00 1.000000e+00 2.745884e-03\n"
    "P3: 7.215377e+02 0.000000e+00 6.095593e+02 -3.395242e+02 0.000000e+00 7.215377e+02 "
    "1.728540e+02 2.199936e+00 0.000000e+00 0.000000e+00 1.000000e+00 2.729905e-03\n"
    "R_rect 9.999239e-01 9.837760e-03 -7.445048e-03 -9.869795e-03 9.999421e-01 "
    "-4.278459e-03 7.402527e-03 4.351614e-03 9.999631e-01\n"
    "Tr_velo_cam 7.533745e-03 -9.999714e-01 -6.166020e-04 -4.069766e-03 1.480249e-02 "
    "7.280733e-04 -9.998902e-01 -7.631618e-02 9.998621e-01 7.523790e-03 1.480755e-02 "
    "-2.717806e-01\n"
    "Tr_imu_velo 9.999976e-01 7.553071e-04 -2.035826e-03 -8.086759e-01 -7.854027e-04 "
    "9.998898e-01 -1.482298e-02 3.195559e-01 2.024406e-03 1.482454e-02 9.998881e-01 "
    "-7.997231e-01\n";

Eigen::Matrix4d matrix_3x4(const std::vector<double>& v) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c)
            m(r, c) = v[static_cast<std::size_t>(r * 4 + c)];
    }
    return m;
}

struct Calib {
    Eigen::Matrix<double, 3, 4> P2;
    Eigen::Matrix4d R_rect = Eigen::Matrix4d::Identity();
    Eigen::Matrix4d Tr_velo_cam;
    Eigen::Matrix4d Tr_imu_velo;
};

Calib fixture_calib() {
    Calib c;
    c.P2 = matrix_3x4({7.215377e+02, 0, 6.095593e+02, 4.485728e+01, 0, 7.215377e+02, 1.728540e+02,
                       2.163791e-01, 0, 0, 1, 2.745884e-03})
               .topRows<3>();
    const double r[9] = {9.999239e-01,  9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01,
                         -4.278459e-03, 7.402527e-03, 4.351614e-03,  9.999631e-01};
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k)
            c.R_rect(i, k) = r[i * 3 + k];
    }
    c.Tr_velo_cam = matrix_3x4({7.533745e-03, -9.999714e-01, -6.166020e-04, -4.069766e-03,
                                1.480249e-02, 7.280733e-04, -9.998902e-01, -7.631618e-02,
                                9.998621e-01, 7.523790e-03, 1.480755e-02, -2.717806e-01});
    c.Tr_imu_velo = matrix_3x4({9.999976e-01, 7.553071e-04, -2.035826e-03, -8.086759e-01,
                                -7.854027e-04, 9.998898e-01, -1.482298e-02, 3.195559e-01,
                                2.024406e-03, 1.482454e-02, 9.998881e-01, -7.997231e-01});
    return c;
}

Eigen::Matrix4d velo_from_rect(const Calib& c) {
    return (c.R_rect * c.Tr_velo_cam).inverse();
}

constexpr double kLat0Deg = 49.0;
constexpr double kEarthRadiusM = 6378137.0;
constexpr std::size_t kFrames = 3;

// One oxts line (30 fields as the devkit writes them; only the first six are used).
std::string oxts_line(double lat, double lon, double yaw) {
    char line[512];
    std::snprintf(line, sizeof(line),
                  "%.12f %.12f 120.0 0 0 %.12f 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 4 10 4 4 "
                  "4\n",
                  lat, lon, yaw);
    return line;
}

// An object in rectified camera 0 coordinates per frame (bottom centre), KITTI label fields.
struct Object {
    long track;
    const char* type;
    double h, w, l;
    double rotation_y;
    std::vector<std::optional<Eigen::Vector3d>> bottom_rect;  // per frame; empty = absent
};

// A car driving with the ego car (same place in the camera in every frame: 10 m/s in the world),
// a van parked in frame 0 only, and a pedestrian standing still in the world in frames 1 and 2
// (1 m closer to the camera every frame, as the ego car drives 1 m per frame).
const std::vector<Object> kObjects = {
    {5,
     "Car",
     1.5,
     1.6,
     3.9,
     -std::numbers::pi / 2,
     {Eigen::Vector3d(1.5, 1.6, 15.0), Eigen::Vector3d(1.5, 1.6, 15.0),
      Eigen::Vector3d(1.5, 1.6, 15.0)}},
    {7, "Van", 2.0, 1.9, 5.0, 0.3, {Eigen::Vector3d(-6.0, 1.7, 25.0), std::nullopt, std::nullopt}},
    {2,
     "Pedestrian",
     1.8,
     0.6,
     0.8,
     0.0,
     {std::nullopt, Eigen::Vector3d(-4.0, 1.7, 9.0), Eigen::Vector3d(-4.0, 1.7, 8.0)}},
};

void write_sequence(const std::filesystem::path& root, const std::string& seq, double yaw) {
    const Calib c = fixture_calib();
    io::write_text_atomic(root / "calib" / (seq + ".txt"), kCalib);
    // 1 m per frame along the heading: east is +lon, north is +lat (devkit Mercator, scale
    // cos(lat0): 1 m of longitude is 1 / (s * er) rad, 1 m of latitude 1 / er rad near lat0).
    const double s = std::cos(kLat0Deg * std::numbers::pi / 180.0);
    std::string oxts;
    for (std::size_t f = 0; f < kFrames; ++f) {
        const double d = static_cast<double>(f);
        const double east = yaw == 0.0 ? d : 0.0;
        const double north = yaw == 0.0 ? 0.0 : d;
        oxts += oxts_line(kLat0Deg + north / kEarthRadiusM * 180.0 / std::numbers::pi,
                          8.4 + east / (s * kEarthRadiusM) * 180.0 / std::numbers::pi, yaw);
    }
    io::write_text_atomic(root / "oxts" / (seq + ".txt"), oxts);
    std::string labels;
    char line[320];
    for (std::size_t f = 0; f < kFrames; ++f) {
        for (const Object& o : kObjects) {
            if (!o.bottom_rect[f]) continue;
            const Eigen::Vector3d& b = *o.bottom_rect[f];
            std::snprintf(line, sizeof(line),
                          "%zu %ld %s 0 0 0.00 100.00 100.00 200.00 200.00 %.6f %.6f %.6f %.6f "
                          "%.6f %.6f %.6f\n",
                          f, o.track, o.type, o.h, o.w, o.l, b.x(), b.y(), b.z(), o.rotation_y);
            labels += line;
        }
        std::snprintf(line, sizeof(line),
                      "%zu -1 DontCare -1 -1 -10 500 150 540 180 -1 -1 -1 -1000 -1000 -1000 -10\n",
                      f);
        labels += line;
    }
    io::write_text_atomic(root / "label_02" / (seq + ".txt"), labels);
    // Scans: a grid of 45 points inside the car in every frame, plus two far away.
    const Eigen::Matrix4d T = velo_from_rect(c);
    const core::Image8 image{1242, 375, 3, std::vector<std::uint8_t>(1242 * 375 * 3, 90)};
    for (std::size_t f = 0; f < kFrames; ++f) {
        std::vector<float> values;
        for (int i = -2; i <= 2; ++i) {
            for (int j = 1; j <= 3; ++j) {
                for (int k = -1; k <= 1; ++k) {
                    const Eigen::Vector3d p_rect =
                        *kObjects[0].bottom_rect[f] + Eigen::Vector3d(i * 0.3, -j * 0.35, k * 0.7);
                    const Eigen::Vector4d p = T * p_rect.homogeneous();
                    values.insert(values.end(),
                                  {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z()), 0.5F});
                }
            }
        }
        values.insert(values.end(), {40.0F, 10.0F, -1.5F, 0.1F, 5.0F, -20.0F, 0.0F, 0.2F});
        char stem[16];
        std::snprintf(stem, sizeof(stem), "%06zu", f);
        io::write_file_atomic(
            root / "velodyne" / seq / (std::string(stem) + ".bin"),
            {reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(float)});
        io::write_image8(root / "image_02" / seq / (std::string(stem) + ".png"), image);
    }
}

void write_fixture(const std::filesystem::path& root) {
    write_sequence(root, "0000", 0.0);                   // east
    write_sequence(root, "0001", std::numbers::pi / 2);  // north
}

// The vehicle frame is the Velodyne frame 1.73 m down; the IMU frame is Tr_imu_velo^-1 of the
// Velodyne: T_imu_vehicle = Tr_imu_velo^-1 * shift(-1.73).
Eigen::Matrix4d imu_from_vehicle(const Calib& c) {
    Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
    shift(2, 3) = -1.73;
    return c.Tr_imu_velo.inverse() * shift;
}

TEST(KittiTracking, SequencesWithPosesTracksAndCameras) {
    test::TempDir dir;
    write_fixture(dir / "training");
    io::convert_dataset("kitti", dir / "training", dir / "out");
    const Calib c = fixture_calib();
    const Eigen::Matrix4d A = imu_from_vehicle(c);
    const Eigen::Matrix3d R_A = A.topLeftCorner<3, 3>();
    double max_error_px = 0.0;
    double max_pose_error_m = 0.0;
    double max_centre_error_m = 0.0;
    for (const char* seq : {"0000", "0001"}) {
        SCOPED_TRACE(seq);
        const io::SequenceReader sequence(dir / "out" / seq);
        ASSERT_EQ(sequence.frame_count(), kFrames);
        EXPECT_EQ(sequence.info().name, std::string("kitti-tracking-") + seq);
        EXPECT_DOUBLE_EQ(sequence.info().frame_rate_hz, 10.0);
        ASSERT_EQ(sequence.info().cameras.size(), 1U);
        const core::CameraSensor& camera = sequence.info().cameras[0];
        EXPECT_EQ(camera.name, "image_02");
        EXPECT_EQ(camera.model.width_px(), 1242);
        EXPECT_EQ(camera.model.height_px(), 375);
        EXPECT_EQ(sequence.read_lidar(1, 0).size(), 47U);

        // Poses: world = the first frame's vehicle frame; a straight drive of 1 m per frame
        // along the IMU's heading is R_A^T (f, 0, 0) in it, with no rotation.
        for (std::size_t f = 0; f < kFrames; ++f) {
            const core::FramePose& pose = sequence.poses()[f];
            EXPECT_NEAR(pose.timestamp_s, static_cast<double>(f) / 10.0, 1e-12);
            const Eigen::Vector3d expected =
                R_A.transpose() * Eigen::Vector3d(static_cast<double>(f), 0.0, 0.0);
            max_pose_error_m =
                std::max(max_pose_error_m, (pose.T_world_vehicle.translation() - expected).norm());
            EXPECT_LT((pose.T_world_vehicle.rotation() - Eigen::Matrix3d::Identity())
                          .cwiseAbs()
                          .maxCoeff(),
                      1e-9);
        }

        // Tracks: KITTI 5 (Car) -> 1, 7 (Van) -> 2, 2 (Pedestrian) -> 3, by first appearance.
        const std::vector<core::Track> tracks =
            io::read_boxes(dir / "out" / seq / "gt" / "boxes.json", kFrames);
        ASSERT_EQ(tracks.size(), 3U);
        EXPECT_EQ(tracks[0].id, 1U);
        EXPECT_EQ(tracks[0].class_id, core::ClassId::kCar);
        ASSERT_EQ(tracks[0].boxes.size(), 3U);
        EXPECT_EQ(tracks[1].class_id, core::ClassId::kCar);  // Van
        ASSERT_EQ(tracks[1].boxes.size(), 1U);
        EXPECT_EQ(tracks[2].class_id, core::ClassId::kPedestrian);
        ASSERT_EQ(tracks[2].boxes.size(), 2U);
        EXPECT_EQ(tracks[2].boxes[0].frame, 1U);
        EXPECT_EQ(tracks[0].motion, core::MotionState::kDynamic);  // 10 m/s with the ego car
        EXPECT_EQ(tracks[1].motion, core::MotionState::kStatic);
        EXPECT_EQ(tracks[2].motion, core::MotionState::kStatic);  // still in the world
        for (const core::TrackBox& box : tracks[0].boxes)
            EXPECT_EQ(box.num_points, 45U);

        // Box centres through the converted camera land where P2 * R_rect * Tr_velo_cam puts
        // the labels' centres.
        const std::size_t object_of_track[3] = {0, 1, 2};
        for (std::size_t t = 0; t < tracks.size(); ++t) {
            const Object& o = kObjects[object_of_track[t]];
            for (const core::TrackBox& box : tracks[t].boxes) {
                const Eigen::Vector3d centre_rect =
                    *o.bottom_rect[box.frame] - Eigen::Vector3d(0.0, o.h / 2.0, 0.0);
                const Eigen::Vector3d x = c.P2 * centre_rect.homogeneous();
                const auto pixel =
                    camera.model.project(camera.T_vehicle_camera.inverse() * box.box.center);
                ASSERT_TRUE(pixel);
                max_error_px = std::max(max_error_px, (*pixel - x.head<2>() / x.z()).norm());
                // The same centre taken back to the Velodyne frame (1.73 m up) and through
                // KITTI's whole chain with the file's own (unsnapped) matrices.
                const Eigen::Vector4d velo =
                    (box.box.center - Eigen::Vector3d(0.0, 0.0, 1.73)).homogeneous();
                const Eigen::Vector3d y = c.P2 * (c.R_rect * c.Tr_velo_cam * velo);
                max_error_px = std::max(max_error_px, (*pixel - y.head<2>() / y.z()).norm());
                max_centre_error_m = std::max(
                    max_centre_error_m,
                    ((velo_from_rect(c) * centre_rect.homogeneous()).head<3>() - velo.head<3>())
                        .norm());
                EXPECT_NEAR(box.box.size.z(), o.h, 1e-9);
            }
        }
        EXPECT_NEAR(tracks[0].boxes[0].box.heading_rad, 0.0, 0.02);
    }
    std::printf(
        "[ measure  ] kitti tracking: max reprojection difference to P2*R_rect*"
        "Tr_velo_cam: %.2e px; box centres %.2e m from the raw chain's; max pose error on the "
        "straight drives: %.2e m\n",
        max_error_px, max_centre_error_m, max_pose_error_m);
    EXPECT_LT(max_error_px, 1e-3);
    EXPECT_LT(max_centre_error_m, 1e-4);
    EXPECT_LT(max_pose_error_m, 1e-3);
}

// gt/points/ from the boxes, frame by frame, with the zopp track ids of gt/boxes.json. Known
// answers: every frame's 45 grid points lie in the car (track 1), the two far points in nothing;
// a point added at the pedestrian's centre in frame 1 (KITTI track 2, zopp's 3 by first
// appearance) takes the pedestrian's class and id.
TEST(KittiTracking, PointLabelsFromTheBoxes) {
    test::TempDir dir;
    write_fixture(dir / "training");
    const Calib c = fixture_calib();
    const Object& pedestrian = kObjects[2];
    const Eigen::Vector4d p =
        velo_from_rect(c) *
        (*pedestrian.bottom_rect[1] - Eigen::Vector3d(0, pedestrian.h / 2, 0)).homogeneous();
    const std::filesystem::path scan = dir / "training" / "velodyne" / "0000" / "000001.bin";
    std::vector<std::uint8_t> bytes = io::read_file_bytes(scan);
    const float v[4] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                        static_cast<float>(p.z()), 0.3F};
    bytes.insert(bytes.end(), reinterpret_cast<const std::uint8_t*>(v),
                 reinterpret_cast<const std::uint8_t*>(v) + sizeof(v));
    io::write_file_atomic(scan, bytes);
    io::convert_dataset("kitti", dir / "training", dir / "out");

    const std::filesystem::path seq = dir / "out" / "0000";
    EXPECT_EQ(io::read_gt_point_labels(seq), io::kPointLabelsFromBoxes);
    const auto car = static_cast<std::uint16_t>(core::ClassId::kCar);
    for (std::size_t f = 0; f < kFrames; ++f) {
        SCOPED_TRACE(f);
        const std::size_t n = f == 1 ? 48 : 47;
        char stem[16];
        std::snprintf(stem, sizeof(stem), "%06zu.bin", f);
        const std::vector<core::PointLabel> labels =
            io::read_point_labels(seq / "gt" / "points" / stem, n);
        for (std::size_t i = 0; i < 45; ++i) {
            EXPECT_EQ(labels[i].class_id, car);
            EXPECT_EQ(labels[i].instance_id, 1U);
        }
        for (std::size_t i = 45; i < 47; ++i) {
            EXPECT_EQ(labels[i].class_id, 0U);
            EXPECT_EQ(labels[i].instance_id, 0U);
        }
        if (f == 1) {
            EXPECT_EQ(labels[47].class_id, static_cast<std::uint16_t>(core::ClassId::kPedestrian));
            EXPECT_EQ(labels[47].instance_id, 3U);
        }
    }
}

// The supported mode end to end: a converted KITTI sequence's box-derived labels drive the boxes
// stage alone (`zopp run SEQ --from boxes --until boxes --set boxes.labels=truth`). Known answer:
// the car's 45 points in every frame give one car track whose boxes stay near the truth car.
// The grid is the car's central 1.4 m (of 3.9 m) along its length, and completion grows a partial
// view to the class prior away from the sensor, moving the centre by up to half the difference
// (1.6 m measured): the centre is checked within 2 m, the heading's axis within 30 degrees.
TEST(KittiTracking, BoxesStageRunsOnTheDerivedLabels) {
    test::TempDir dir;
    write_fixture(dir / "training");
    io::convert_dataset("kitti", dir / "training", dir / "out");
    const std::filesystem::path seq = dir / "out" / "0000";
    const test::CliResult r =
        test::run_zopp(dir, "run " + seq.string() + " --out " + (dir / "run").string() +
                                " --from boxes --until boxes --set boxes.labels=truth");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<core::Track> truth = io::read_boxes(seq / "gt" / "boxes.json", kFrames);
    const std::vector<core::Track> pred = io::read_boxes(dir / "run" / "boxes.json", kFrames);
    std::size_t car_tracks = 0;
    for (const core::Track& track : pred) {
        if (track.class_id != core::ClassId::kCar) continue;
        ++car_tracks;
        EXPECT_EQ(track.id, 1U);  // the instance id of the labels: truth track 1
        ASSERT_FALSE(track.boxes.empty());
        for (const core::TrackBox& box : track.boxes) {
            const core::Box3& t = truth[0].boxes[box.frame].box;
            const double offset_m = (box.box.center - t.center).head<2>().norm();
            std::printf("[ measure  ] kitti truth-label boxes: frame %zu centre %.2f m off\n",
                        box.frame, offset_m);
            EXPECT_LT(offset_m, 2.0) << "frame " << box.frame;
            const double axis =
                std::abs(std::remainder(box.box.heading_rad - t.heading_rad, std::numbers::pi));
            EXPECT_LT(axis, std::numbers::pi / 6) << "frame " << box.frame;
        }
    }
    EXPECT_EQ(car_tracks, 1U);
}

void expect_input_error(const std::filesystem::path& root,
                        const std::string& file,
                        const std::string& problem) {
    const std::filesystem::path out = root.parent_path() / "out";
    try {
        io::convert_dataset("kitti", root, out);
        FAIL() << "no error";
    } catch (const io::InputError& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find(file), std::string::npos) << what;
        EXPECT_NE(what.find(problem), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(KittiTracking, TruncatedScanIsAClearError) {
    test::TempDir dir;
    write_fixture(dir / "training");
    const std::filesystem::path scan = dir / "training" / "velodyne" / "0001" / "000001.bin";
    std::vector<std::uint8_t> bytes = io::read_file_bytes(scan);
    bytes.resize(bytes.size() - 5);
    io::write_file_atomic(scan, bytes);
    expect_input_error(dir / "training", "0001/000001.bin", "truncated");
}

TEST(KittiTracking, BadCalibrationLineIsAClearError) {
    test::TempDir dir;
    write_fixture(dir / "training");
    io::write_text_atomic(dir / "training" / "calib" / "0001.txt",
                          std::string(kCalib) + "R_rect 1 0 0 0 1 0 0 0 one\n");
    expect_input_error(dir / "training", "calib/0001.txt", "R_rect: \"one\" is not a number");
}

TEST(KittiTracking, ShortOxtsIsAClearError) {
    test::TempDir dir;
    write_fixture(dir / "training");
    io::write_text_atomic(dir / "training" / "oxts" / "0000.txt", oxts_line(49.0, 8.4, 0.0));
    expect_input_error(dir / "training", "oxts/0000.txt", "frame 2 has a scan");
}

}  // namespace
}  // namespace zopp
