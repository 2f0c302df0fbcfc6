// SPDX-License-Identifier: MIT
// The Argoverse 2 reader on the public sensor log sample: sweep and cuboid counts, the
// point-in-cuboid counts of num_interior_pts, and the cuboid-derived point classes against the
// sample's flow_labels classes.
#include "zopp/io/av2/av2_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/core/box.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp {
namespace {

const std::filesystem::path kLog =
    std::filesystem::path(ZOPP_SHARED_DATA) / "argoverse2" / "sensor_val_7fab2350";

// AnnotationCategories in enum order from 1 (flow_labels "classes"; 0 = NONE).
const std::vector<std::string> kCategories = {"NONE",
                                              "ANIMAL",
                                              "ARTICULATED_BUS",
                                              "BICYCLE",
                                              "BICYCLIST",
                                              "BOLLARD",
                                              "BOX_TRUCK",
                                              "BUS",
                                              "CONSTRUCTION_BARREL",
                                              "CONSTRUCTION_CONE",
                                              "DOG",
                                              "LARGE_VEHICLE",
                                              "MESSAGE_BOARD_TRAILER",
                                              "MOBILE_PEDESTRIAN_CROSSING_SIGN",
                                              "MOTORCYCLE",
                                              "MOTORCYCLIST",
                                              "OFFICIAL_SIGNALER",
                                              "PEDESTRIAN",
                                              "RAILED_VEHICLE",
                                              "REGULAR_VEHICLE",
                                              "SCHOOL_BUS",
                                              "SIGN",
                                              "STOP_SIGN",
                                              "STROLLER",
                                              "TRAFFIC_LIGHT_TRAILER",
                                              "TRUCK",
                                              "TRUCK_CAB",
                                              "VEHICULAR_TRAILER",
                                              "WHEELCHAIR",
                                              "WHEELED_DEVICE",
                                              "WHEELED_RIDER"};

TEST(Av2Sample, SweepsCuboidsAndPointLabels) {
    if (!std::filesystem::exists(kLog)) {
        GTEST_SKIP() << "the Argoverse 2 sample is absent (" << kLog.string()
                     << "): see ../shared/data/SOURCES.md";
    }
    test::TempDir dir;
    io::convert_dataset("av2", kLog, dir / "seq");
    const io::SequenceReader sequence(dir / "seq");
    EXPECT_EQ(io::read_gt_point_labels(dir / "seq"), io::kPointLabelsFromBoxes);
    ASSERT_EQ(sequence.frame_count(), 2U);
    ASSERT_EQ(sequence.info().lidars.size(), 2U);
    EXPECT_NEAR(sequence.poses()[1].timestamp_s - sequence.poses()[0].timestamp_s, 0.100196, 1e-6);
    const std::vector<std::size_t> expected_points = {99229, 99466};
    const std::vector<core::Track> tracks = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 2);
    for (std::size_t f = 0; f < 2; ++f) {
        core::PointCloud all;
        for (std::size_t l = 0; l < 2; ++l) {
            const core::PointCloud cloud = sequence.read_lidar(f, l);
            all.points.insert(all.points.end(), cloud.points.begin(), cloud.points.end());
        }
        EXPECT_EQ(all.size(), expected_points[f]);
        std::size_t boxes = 0;
        std::size_t exact = 0;
        for (const core::Track& track : tracks) {
            for (const core::TrackBox& box : track.boxes) {
                if (box.frame != f) continue;
                ++boxes;
                const core::PointInBox inside(box.box);
                std::uint32_t n = 0;
                for (std::size_t p = 0; p < all.size(); ++p) {
                    n += inside(all.xyz(p).cast<double>()) ? 1U : 0U;
                }
                exact += n == box.num_points ? 1U : 0U;
            }
        }
        std::printf(
            "[ measure  ] av2 frame %zu: %zu points, %zu cuboids, %zu with exactly "
            "num_interior_pts points\n",
            f, all.size(), boxes, exact);
        // 81 cuboids per sweep, minus the one stroller (no zopp class).
        EXPECT_EQ(boxes, 80U);
        EXPECT_GE(static_cast<double>(exact), 0.95 * static_cast<double>(boxes));
    }

    // Frame 0's labels against flow_labels.bin (16-byte records, class at byte 12), which the
    // sample derived from the same cuboids; the order of points is up_lidar then down_lidar in
    // zopp and the sweep's order in flow_labels, so compare class histograms per zopp class.
    const std::vector<std::uint8_t> flow =
        io::read_file_bytes(kLog / "derived" / "flow_labels.bin");
    const std::vector<core::PointLabel> labels =
        io::read_point_labels(dir / "seq" / "gt" / "points" / "000000.bin", expected_points[0]);
    std::vector<std::size_t> ours(core::kNumClasses, 0);
    std::vector<std::size_t> theirs(core::kNumClasses, 0);
    for (const core::PointLabel& label : labels)
        ++ours[label.class_id];
    ASSERT_EQ(flow.size(), expected_points[0] * 16);
    for (std::size_t p = 0; p < expected_points[0]; ++p) {
        const std::uint8_t c = flow[p * 16 + 12];
        ASSERT_LT(c, kCategories.size());
        const auto class_id = io::av2::class_of_category(kCategories[c]);
        ++theirs[static_cast<std::size_t>(class_id.value_or(core::ClassId::kUnlabeled))];
    }
    // flow_labels were made by av2's scene-flow tooling, whose point-in-cuboid test is not
    // exactly ours (measured: within 4% for vehicles, 15% for small classes): a loose bound.
    for (std::size_t c = 1; c < core::kNumClasses; ++c) {
        if (theirs[c] + ours[c] > 0) {
            std::printf("[ measure  ] av2 frame 0 %-18s %6zu points (flow_labels: %zu)\n",
                        std::string(core::class_name(static_cast<core::ClassId>(c))).c_str(),
                        ours[c], theirs[c]);
        }
        const double tolerance = 0.2 * static_cast<double>(theirs[c]) + 25.0;
        EXPECT_NEAR(static_cast<double>(ours[c]), static_cast<double>(theirs[c]), tolerance)
            << core::class_name(static_cast<core::ClassId>(c));
    }
    const std::string status = std::to_string(std::system(
        (std::string(ZOPP_EXE) + " info " + (dir / "seq").string() + " >/dev/null").c_str()));
    EXPECT_EQ(status, "0");
}

// The split of a sweep into up_lidar (laser_number 0..31) and down_lidar (32..63) is not
// documented by Argoverse; check it against the extrinsics: a laser's returns have one
// elevation angle in its own sensor's frame (a VLP-32C ring), and smear in the other's.
TEST(Av2Sample, LaserSplitMatchesTheExtrinsics) {
    if (!std::filesystem::exists(kLog)) {
        GTEST_SKIP() << "the Argoverse 2 sample is absent (" << kLog.string()
                     << "): see ../shared/data/SOURCES.md";
    }
    test::TempDir dir;
    io::convert_dataset("av2", kLog, dir / "seq");
    const io::SequenceReader sequence(dir / "seq");
    ASSERT_EQ(sequence.info().lidars.size(), 2U);
    ASSERT_EQ(sequence.info().lidars[0].name, "up_lidar");
    // Both are VLP-32C: its manual's 32 vertical angles, -25 to +15 degrees (docs/formats.md).
    for (const core::LidarSensor& lidar : sequence.info().lidars) {
        ASSERT_EQ(lidar.beam_elevations_deg.size(), 32U);
        EXPECT_DOUBLE_EQ(lidar.beam_elevations_deg.front(), -25.0);
        EXPECT_DOUBLE_EQ(lidar.beam_elevations_deg.back(), 15.0);
    }
    // The first sweep's raw records (20 bytes: float32 x, y, z; uint8 intensity, laser_number).
    std::filesystem::path sweep;
    for (const auto& entry :
         std::filesystem::directory_iterator(kLog / "derived" / "sensors" / "lidar"))
        if (sweep.empty() || entry.path() < sweep) sweep = entry.path();
    const std::vector<std::uint8_t> raw = io::read_file_bytes(sweep);
    ASSERT_EQ(raw.size() % 20, 0U);
    struct Return {
        Eigen::Vector3d p;
        int laser;
    };
    std::vector<Return> returns;
    std::size_t lower_half = 0;
    for (std::size_t k = 0; k < raw.size(); k += 20) {
        float xyz[3];
        std::memcpy(xyz, &raw[k], sizeof xyz);
        returns.push_back({Eigen::Vector3d(xyz[0], xyz[1], xyz[2]), raw[k + 13]});
        lower_half += raw[k + 13] < 32 ? 1U : 0U;
    }
    EXPECT_EQ(sequence.read_lidar(0, 0).size(), lower_half);
    EXPECT_EQ(sequence.read_lidar(0, 1).size(), returns.size() - lower_half);
    // Median over lasers [first, first + 32) of the spread (std) of their elevation angles in
    // the frame of LiDAR l.
    const auto ring_spread_deg = [&](int first, std::size_t l) {
        const core::SE3 T_lidar_vehicle = sequence.info().lidars[l].T_vehicle_lidar.inverse();
        std::vector<double> spreads;
        for (int laser = first; laser < first + 32; ++laser) {
            double sum = 0.0, sum2 = 0.0;
            std::size_t n = 0;
            for (const Return& r : returns) {
                if (r.laser != laser) continue;
                const Eigen::Vector3d q = T_lidar_vehicle * r.p;
                const double e = std::atan2(q.z(), q.head<2>().norm()) * 180.0 / std::numbers::pi;
                sum += e;
                sum2 += e * e;
                ++n;
            }
            if (n < 10) continue;
            const double mean = sum / static_cast<double>(n);
            spreads.push_back(
                std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean)));
        }
        std::nth_element(spreads.begin(),
                         spreads.begin() + static_cast<std::ptrdiff_t>(spreads.size() / 2),
                         spreads.end());
        return spreads[spreads.size() / 2];
    };
    const double up_in_up = ring_spread_deg(0, 0), up_in_down = ring_spread_deg(0, 1);
    const double down_in_down = ring_spread_deg(32, 1), down_in_up = ring_spread_deg(32, 0);
    std::printf(
        "[ measure  ] av2 ring elevation spread: lasers 0-31 %.3f deg in up_lidar, %.3f in "
        "down_lidar; lasers 32-63 %.3f in down_lidar, %.3f in up_lidar\n",
        up_in_up, up_in_down, down_in_down, down_in_up);
    EXPECT_LT(2.0 * up_in_up, up_in_down);
    EXPECT_LT(2.0 * down_in_down, down_in_up);
}

}  // namespace
}  // namespace zopp
