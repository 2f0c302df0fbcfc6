// SPDX-License-Identifier: MIT
// The nuScenes reader on the two public samples: counts, the LIDAR_TOP -> vehicle conversion
// (points inside boxes), and the camera calibration (box points project inside the 2D boxes).
#include "zopp/io/nuscenes/nuscenes_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/core/box.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp {
namespace {

const std::filesystem::path kNuscenes = std::filesystem::path(ZOPP_SHARED_DATA) / "nuscenes";
const std::filesystem::path kKeyframe = kNuscenes / "scene-0061_keyframe_mmdet3d_demo";
const std::filesystem::path kSeq11 = kNuscenes / "seq11_lidarseg_boxes_surroundocc";

#define SKIP_IF_ABSENT(folder)                                                 \
    if (!std::filesystem::exists(folder)) {                                    \
        GTEST_SKIP() << "the nuScenes sample is absent (" << (folder).string() \
                     << "): see ../shared/data/SOURCES.md";                    \
    }

std::size_t points_inside(const core::PointCloud& cloud, const core::Box3& box) {
    const core::PointInBox inside(box);
    std::size_t n = 0;
    for (std::size_t p = 0; p < cloud.size(); ++p)
        n += inside(cloud.xyz(p).cast<double>()) ? 1U : 0U;
    return n;
}

TEST(NuscenesKeyframe, CountsAndPointsInsideBoxes) {
    SKIP_IF_ABSENT(kKeyframe);
    test::TempDir dir;
    io::convert_dataset("nuscenes", kKeyframe, dir / "seq");
    const io::SequenceReader sequence(dir / "seq");
    ASSERT_EQ(sequence.info().cameras.size(), 6U);
    ASSERT_EQ(sequence.info().lidars.size(), 1U);
    for (const core::CameraSensor& camera : sequence.info().cameras) {
        EXPECT_EQ(camera.model.width_px(), 1600);
        EXPECT_EQ(camera.model.height_px(), 900);
    }
    const core::PointCloud cloud = sequence.read_lidar(0, 0);
    EXPECT_EQ(cloud.size(), 34688U);
    const std::vector<core::Track> tracks = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 1);
    // 69 instances, 22 of them barriers (label 9, zopp's barrier class); label -1 marks an
    // ignored box: 68 boxes, every nuScenes detection class included.
    const io::Json info = io::load_json_file(kKeyframe / "derived" / "info.json", "");
    ASSERT_EQ(info["data_list"][0]["instances"].size(), 69U);
    std::size_t convertible = 0;
    std::size_t barriers_in = 0;
    for (const auto& instance : info["data_list"][0]["instances"]) {
        const int label = instance["bbox_label_3d"].get<int>();
        convertible += label >= 0 ? 1U : 0U;
        barriers_in += label == 9 ? 1U : 0U;
    }
    EXPECT_EQ(barriers_in, 22U);
    EXPECT_EQ(tracks.size(), convertible);
    EXPECT_EQ(tracks.size(), 68U);
    const auto barriers = std::count_if(tracks.begin(), tracks.end(), [](const core::Track& t) {
        return t.class_id == core::ClassId::kBarrier;
    });
    EXPECT_EQ(barriers, 22);
    // SOURCES.md: 61 of 69 boxes contain exactly num_lidar_pts points; with the boxes and the
    // points both moved to the vehicle frame, the count must survive.
    std::size_t exact = 0;
    for (const core::Track& track : tracks) {
        exact += points_inside(cloud, track.boxes[0].box) == track.boxes[0].num_points ? 1U : 0U;
    }
    std::printf("[ measure  ] keyframe: %zu of %zu boxes hold exactly num_lidar_pts points\n",
                exact, tracks.size());
    EXPECT_GE(static_cast<double>(exact), 0.85 * static_cast<double>(tracks.size()));
    // The vehicle frame: the LiDAR sits about 1.8 m up, x forward.
    EXPECT_NEAR(sequence.info().lidars[0].T_vehicle_lidar.translation().z(), 1.84, 0.05);
    // The HDL-32E's beam table (docs/formats.md): 32 beams, 4/3 degree apart.
    const std::vector<double>& table = sequence.info().lidars[0].beam_elevations_deg;
    ASSERT_EQ(table.size(), 32U);
    EXPECT_DOUBLE_EQ(table.front(), -30.667);
    EXPECT_DOUBLE_EQ(table.back(), 10.667);
    const std::string status = std::to_string(std::system(
        (std::string(ZOPP_EXE) + " info " + (dir / "seq").string() + " >/dev/null").c_str()));
    EXPECT_EQ(status, "0");
}

// Each camera 2D box (cam_instances) is matched to the converted 3D box whose centre projects
// nearest to its center_2d; the box's LiDAR points, projected with the converted calibration,
// must fall mostly inside the 2D box.
TEST(NuscenesKeyframe, BoxPointsProjectInsideTheCamera2dBoxes) {
    SKIP_IF_ABSENT(kKeyframe);
    test::TempDir dir;
    io::convert_dataset("nuscenes", kKeyframe, dir / "seq");
    const io::SequenceReader sequence(dir / "seq");
    const core::PointCloud cloud = sequence.read_lidar(0, 0);
    const std::vector<core::Track> tracks = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 1);
    const io::Json info = io::load_json_file(kKeyframe / "derived" / "info.json", "");
    const io::Json& cam_instances = info["data_list"][0]["cam_instances"];
    std::size_t checked = 0;
    std::size_t good = 0;
    std::vector<double> centre_errors_px;
    for (const core::CameraSensor& camera : sequence.info().cameras) {
        const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
        for (const auto& instance : cam_instances[camera.name]) {
            const Eigen::Vector2d centre_2d(instance["center_2d"][0].get<double>(),
                                            instance["center_2d"][1].get<double>());
            const std::vector<double> bbox = instance["bbox"].get<std::vector<double>>();
            double best = 1e9;
            const core::Track* match = nullptr;
            for (const core::Track& track : tracks) {
                const auto pixel =
                    camera.model.project(T_camera_vehicle * track.boxes[0].box.center);
                if (pixel && (*pixel - centre_2d).norm() < best) {
                    best = (*pixel - centre_2d).norm();
                    match = &track;
                }
            }
            if (match == nullptr || best > 20.0) continue;  // no converted box near it
            centre_errors_px.push_back(best);
            const core::PointInBox inside(match->boxes[0].box);
            std::size_t in_box = 0;
            std::size_t in_2d = 0;
            for (std::size_t p = 0; p < cloud.size(); ++p) {
                if (!inside(cloud.xyz(p).cast<double>())) continue;
                const auto pixel = camera.model.project(
                    T_camera_vehicle * Eigen::Vector3d(cloud.xyz(p).cast<double>()));
                if (!pixel) continue;
                ++in_box;
                in_2d += (pixel->x() >= bbox[0] - 2 && pixel->x() <= bbox[2] + 2 &&
                          pixel->y() >= bbox[1] - 2 && pixel->y() <= bbox[3] + 2)
                             ? 1U
                             : 0U;
            }
            if (in_box == 0) continue;
            ++checked;
            good += static_cast<double>(in_2d) >= 0.9 * static_cast<double>(in_box) ? 1U : 0U;
        }
    }
    std::sort(centre_errors_px.begin(), centre_errors_px.end());
    ASSERT_GE(checked, 20U);
    std::printf(
        "[ measure  ] keyframe: %zu of %zu camera boxes hold >= 90%% of their 3D box's "
        "projected points; median centre reprojection %.3f px over %zu\n",
        good, checked, centre_errors_px[centre_errors_px.size() / 2], centre_errors_px.size());
    EXPECT_GE(static_cast<double>(good), 0.9 * static_cast<double>(checked));
    // center_2d was projected from the box at the camera's own timestamp (ego pose of the image,
    // up to 40 ms from the LiDAR's): a few pixels of ego motion, not a calibration error.
    EXPECT_LT(centre_errors_px[centre_errors_px.size() / 2], 10.0);
}

TEST(NuscenesSeq11, TracksPointLabelsAndPoses) {
    SKIP_IF_ABSENT(kSeq11);
    test::TempDir dir;
    io::convert_dataset("nuscenes", kSeq11, dir / "seq");
    const io::SequenceReader sequence(dir / "seq");
    EXPECT_EQ(io::read_gt_point_labels(dir / "seq"), io::kPointLabelsAnnotated);  // lidarseg
    ASSERT_EQ(sequence.frame_count(), 11U);
    EXPECT_TRUE(sequence.info().cameras.empty());
    const double duration = sequence.poses().back().timestamp_s - sequence.poses()[0].timestamp_s;
    EXPECT_NEAR(duration, 1531884161.949379 - 1531884156.948944, 1e-5);

    const io::Json frames = io::load_json_file(kSeq11 / "derived" / "frames.json", "");
    const std::vector<core::Track> tracks = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 11);
    std::set<std::string> thing_tokens;
    for (const auto& frame : frames["frames"]) {
        for (const auto& box : frame["boxes"]) {
            // Every box category is a thing class, barrier (1) included.
            thing_tokens.insert(box["instance_token"].get<std::string>());
        }
    }
    EXPECT_EQ(tracks.size(), thing_tokens.size());
    std::size_t full_length = 0;
    for (const core::Track& track : tracks)
        full_length += track.boxes.size() == 11 ? 1U : 0U;
    std::printf("[ measure  ] seq11: %zu tracks (%zu in all 11 frames)\n", tracks.size(),
                full_length);

    std::size_t thing_points = 0;
    std::size_t with_instance = 0;
    for (std::size_t f = 0; f < 11; ++f) {
        const core::PointCloud cloud = sequence.read_lidar(f, 0);
        EXPECT_EQ(cloud.size(), frames["frames"][f]["num_points"].get<std::size_t>());
        const std::vector<core::PointLabel> labels = io::read_point_labels(
            dir / "seq" / "gt" / "points" / (io::frame_stem(f) + ".bin"), cloud.size());
        for (const core::PointLabel& label : labels) {
            const auto class_id = static_cast<core::ClassId>(label.class_id);
            if (!core::is_thing(class_id)) {
                EXPECT_EQ(label.instance_id, 0U);
                continue;
            }
            ++thing_points;
            with_instance += label.instance_id != 0 ? 1U : 0U;
        }
    }
    std::printf("[ measure  ] seq11: %zu thing points, %.1f%% inside a box of a track\n",
                thing_points,
                100.0 * static_cast<double>(with_instance) / static_cast<double>(thing_points));
    EXPECT_GT(static_cast<double>(with_instance), 0.9 * static_cast<double>(thing_points));

    // Motion: a moving track's box centres move in the world frame along its heading.
    std::size_t moving = 0;
    std::size_t aligned = 0;
    for (const core::Track& track : tracks) {
        if (track.boxes.size() < 2) continue;
        const core::TrackBox& a = track.boxes.front();
        const core::TrackBox& b = track.boxes.back();
        const Eigen::Vector3d wa = sequence.poses()[a.frame].T_world_vehicle * a.box.center;
        const Eigen::Vector3d wb = sequence.poses()[b.frame].T_world_vehicle * b.box.center;
        if ((wb - wa).head<2>().norm() < 3.0) continue;
        ++moving;
        const Eigen::Vector3d heading =
            sequence.poses()[a.frame].T_world_vehicle.rotation() *
            Eigen::Vector3d(std::cos(a.box.heading_rad), std::sin(a.box.heading_rad), 0.0);
        aligned += heading.head<2>().dot((wb - wa).head<2>().normalized()) > 0.9 ? 1U : 0U;
        EXPECT_EQ(track.motion, core::MotionState::kDynamic);
    }
    EXPECT_GT(moving, 0U);
    EXPECT_EQ(aligned, moving);
}

TEST(NuscenesKeyframe, ATruncatedLidarFileIsNamed) {
    SKIP_IF_ABSENT(kKeyframe);
    test::TempDir dir;
    std::filesystem::copy(kKeyframe, dir / "in", std::filesystem::copy_options::recursive);
    std::filesystem::permissions(dir / "in", std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add);
    const std::string name = "n015-2018-07-24-11-22-45+0800__LIDAR_TOP__1532402927647951.pcd.bin";
    const std::filesystem::path lidar = dir / "in" / name;
    std::filesystem::permissions(lidar, std::filesystem::perms::owner_write,
                                 std::filesystem::perm_options::add);
    std::filesystem::resize_file(lidar, std::filesystem::file_size(lidar) - 8);
    try {
        io::convert_dataset("nuscenes", dir / "in", dir / "out");
        FAIL();
    } catch (const io::InputError& error) {
        EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(NuscenesConvert, ClassTables) {
    EXPECT_EQ(io::nuscenes::class_of_lidarseg16(4), core::ClassId::kCar);
    EXPECT_EQ(io::nuscenes::class_of_lidarseg16(11), core::ClassId::kRoad);
    EXPECT_EQ(io::nuscenes::class_of_lidarseg16(0), core::ClassId::kUnlabeled);
    EXPECT_EQ(io::nuscenes::class_of_lidarseg16(99), core::ClassId::kUnlabeled);
    EXPECT_EQ(io::nuscenes::class_of_detection_name("traffic_cone"),
              core::ClassId::kConstructionCone);
    EXPECT_EQ(io::nuscenes::class_of_detection_name("barrier"), core::ClassId::kBarrier);
    EXPECT_EQ(io::nuscenes::class_of_lidarseg16(1), core::ClassId::kBarrier);
    EXPECT_FALSE(io::nuscenes::class_of_detection_name("sign").has_value());
}

}  // namespace
}  // namespace zopp
