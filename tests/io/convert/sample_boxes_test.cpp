// SPDX-License-Identifier: MIT
// The readers' boxes on every real sample (../shared/data), checked against the sample's own
// numbers read here independently (the derived JSON / CSV, transformed with Eigen in this file):
// per-frame box counts, centres to 1 cm, sizes (length, width, height) to 1 mm and headings to
// 0.01 rad. Each check is proven able to fail: the reader's output, mutated the ways a reader
// goes wrong (one box dropped, boxes shifted 0.2 m against the points, headings flipped 180
// degrees, width and length swapped), must be caught on every sample.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/temp_dir.hpp"
#include "zopp/core/angle.hpp"
#include "zopp/core/taxonomy.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/av2/av2_convert.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/nuscenes/nuscenes_convert.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/io/waymo/waymo_convert.hpp"

namespace zopp {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
const fs::path kData = ZOPP_SHARED_DATA;

struct ExpectedBox {
    std::size_t frame = 0;
    Eigen::Vector3d center;
    Eigen::Vector3d size;  ///< length (along the heading), width, height
    double heading_rad = 0.0;
};

// What is wrong with tracks against the sample's boxes: per frame the counts, then for each
// expected box the output box nearest to it (same frame) and its centre, size and heading.
std::vector<std::string> compare(const std::vector<ExpectedBox>& expected,
                                 const std::vector<core::Track>& tracks,
                                 std::size_t frames) {
    std::vector<std::vector<core::Box3>> got(frames);
    std::vector<std::size_t> want(frames, 0);
    for (const core::Track& track : tracks)
        for (const core::TrackBox& box : track.boxes)
            got.at(box.frame).push_back(box.box);
    for (const ExpectedBox& box : expected)
        ++want.at(box.frame);
    std::vector<std::string> problems;
    for (std::size_t f = 0; f < frames; ++f) {
        if (got[f].size() != want[f]) {
            problems.push_back("frame " + std::to_string(f) + ": " + std::to_string(got[f].size()) +
                               " boxes, the sample has " + std::to_string(want[f]));
        }
    }
    for (const ExpectedBox& box : expected) {
        const core::Box3* nearest = nullptr;
        for (const core::Box3& candidate : got[box.frame]) {
            if (!nearest ||
                (candidate.center - box.center).norm() < (nearest->center - box.center).norm()) {
                nearest = &candidate;
            }
        }
        if (!nearest) continue;
        const double off_m = (nearest->center - box.center).norm();
        const double heading_rad =
            std::abs(core::wrap_angle_rad(nearest->heading_rad - box.heading_rad));
        const double size_m = (nearest->size - box.size).cwiseAbs().maxCoeff();
        if (off_m > 0.01 || heading_rad > 0.01 || size_m > 1e-3) {
            std::ostringstream text;
            text << "frame " << box.frame << " box at (" << box.center.transpose()
                 << "): centre off " << off_m << " m, heading off " << heading_rad
                 << " rad, size off " << size_m << " m";
            problems.push_back(text.str());
        }
    }
    return problems;
}

// The mutations a buggy reader makes.
using Mutation = std::function<void(std::vector<core::Track>&)>;
const std::vector<std::pair<std::string, Mutation>>& mutations() {
    static const std::vector<std::pair<std::string, Mutation>> list = {
        {"a dropped box",
         [](std::vector<core::Track>& tracks) {
             tracks.front().boxes.pop_back();  // the last box of one track
         }},
        {"a 0.2 m shift",
         [](std::vector<core::Track>& tracks) {
             for (core::Track& track : tracks)
                 for (core::TrackBox& box : track.boxes)
                     box.box.center.x() += 0.2;
         }},
        {"a heading flip",
         [](std::vector<core::Track>& tracks) {
             for (core::Track& track : tracks)
                 for (core::TrackBox& box : track.boxes)
                     box.box.heading_rad =
                         core::wrap_angle_rad(box.box.heading_rad + std::numbers::pi);
         }},
        {"a width/length swap",
         [](std::vector<core::Track>& tracks) {
             for (core::Track& track : tracks)
                 for (core::TrackBox& box : track.boxes)
                     std::swap(box.box.size.x(), box.box.size.y());
         }},
    };
    return list;
}

Json load(const fs::path& path) {
    return Json::parse(io::read_file_text(path));
}

Eigen::Matrix4d matrix4(const Json& rows) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m(r, c) =
                rows.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
    return m;
}

double yaw_of(const Eigen::Matrix3d& R) {
    return std::atan2(R(1, 0), R(0, 0));
}

// ---- each sample: its folder, how it converts, its boxes as the sample states them -----------

struct Sample {
    std::string name;
    fs::path input;  ///< what zopp convert takes
    std::string dataset;
    std::function<std::vector<ExpectedBox>()> expected;
};

// Waymo: laser_labels are in the vehicle frame, zopp's; length along the heading.
std::vector<ExpectedBox> waymo_boxes() {
    const Json frame = load(kData / "waymo/pvps_one_frame/derived/frame.json");
    const std::map<std::string, int> types = {{"TYPE_UNKNOWN", 0},
                                              {"TYPE_VEHICLE", 1},
                                              {"TYPE_PEDESTRIAN", 2},
                                              {"TYPE_SIGN", 3},
                                              {"TYPE_CYCLIST", 4}};
    std::vector<ExpectedBox> boxes;
    for (const Json& label : frame["laser_labels"]) {
        if (!io::waymo::class_of_label_type(types.at(label["type"].get<std::string>()))) continue;
        const Json& b = label["box"];
        boxes.push_back(
            {0,
             {b["center_x"].get<double>(), b["center_y"].get<double>(),
              b["center_z"].get<double>()},
             {b["length"].get<double>(), b["width"].get<double>(), b["height"].get<double>()},
             b["heading"].get<double>()});
    }
    return boxes;
}

// nuScenes mmdetection3d info: bbox_3d = [x, y, z (centre), l, w, h, yaw] in LIDAR_TOP, moved
// to the ego frame with lidar2ego.
std::vector<ExpectedBox> nuscenes_keyframe_boxes() {
    const Json info = load(kData / "nuscenes/scene-0061_keyframe_mmdet3d_demo/derived/info.json");
    std::map<int, std::string> names;
    for (const auto& [name, id] : info["metainfo"]["categories"].items())
        names[id.get<int>()] = name;
    std::vector<ExpectedBox> boxes;
    const Json& sample = info["data_list"][0];
    const Eigen::Matrix4d T = matrix4(sample["lidar_points"]["lidar2ego"]);
    for (const Json& instance : sample["instances"]) {
        const int label = instance["bbox_label_3d"].get<int>();
        if (label < 0 || !io::nuscenes::class_of_detection_name(names.at(label))) continue;
        const std::vector<double> b = instance["bbox_3d"].get<std::vector<double>>();
        const Eigen::Vector3d centre = (T * Eigen::Vector4d(b[0], b[1], b[2], 1.0)).head<3>();
        boxes.push_back({0, centre, {b[3], b[4], b[5]}, b[6] + yaw_of(T.topLeftCorner<3, 3>())});
    }
    return boxes;
}

// nuScenes SurroundOcc keyframes: the derived centre, lwh and heading in LIDAR_TOP (SOURCES.md
// computed them from the mmdet3d-v0 boxes), moved with lidar_calibrated_sensor (w, x, y, z).
std::vector<ExpectedBox> nuscenes_seq11_boxes() {
    const Json frames =
        load(kData / "nuscenes/seq11_lidarseg_boxes_surroundocc/derived/frames.json");
    std::vector<ExpectedBox> boxes;
    for (std::size_t f = 0; f < frames["frames"].size(); ++f) {
        const Json& frame = frames["frames"][f];
        const Json& calib = frame["lidar_calibrated_sensor"];
        const std::vector<double> q = calib["rotation"].get<std::vector<double>>();
        const std::vector<double> t = calib["translation"].get<std::vector<double>>();
        const Eigen::Matrix3d R =
            Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
        for (const Json& box : frame["boxes"]) {
            const core::ClassId id =
                io::nuscenes::class_of_lidarseg16(box["category16"].get<unsigned>());
            if (!core::is_thing(id)) continue;
            // The stored boxes are nuScenes' enlarged by SurroundOcc (sizes x 1.1, bottom 0.1 m
            // lower); the reader gives nuScenes' own: shrunk back about the raised bottom.
            const std::vector<double> c = box["center_xyz_lidar"].get<std::vector<double>>();
            const std::vector<double> lwh = box["lwh"].get<std::vector<double>>();
            const double height_m = lwh[2] / 1.1;
            const double centre_z = c[2] - lwh[2] / 2.0 + 0.1 + height_m / 2.0;
            boxes.push_back(
                {f,
                 R * Eigen::Vector3d(c[0], c[1], centre_z) + Eigen::Vector3d(t[0], t[1], t[2]),
                 {lwh[0] / 1.1, lwh[1] / 1.1, height_m},
                 box["heading_yaw_lidar_ccw"].get<double>() + yaw_of(R)});
        }
    }
    return boxes;
}

// Argoverse 2: annotations.csv rows at the two sweeps' timestamps, egovehicle frame (zopp's).
std::vector<ExpectedBox> av2_boxes() {
    const fs::path log = kData / "argoverse2/sensor_val_7fab2350/derived";
    std::vector<long long> sweeps;
    for (const auto& entry : fs::directory_iterator(log / "sensors" / "lidar"))
        sweeps.push_back(std::stoll(entry.path().stem().string()));
    std::sort(sweeps.begin(), sweeps.end());
    std::ifstream csv(log / "annotations.csv");
    std::string line;
    std::getline(csv,
                 line);  // timestamp_ns,track_uuid,category,length_m,width_m,height_m,qw..qz,tx..tz
    std::vector<ExpectedBox> boxes;
    while (std::getline(csv, line)) {
        std::vector<std::string> cell;
        std::stringstream row(line);
        for (std::string value; std::getline(row, value, ',');)
            cell.push_back(value);
        const auto sweep = std::find(sweeps.begin(), sweeps.end(), std::stoll(cell[0]));
        if (sweep == sweeps.end() || !io::av2::class_of_category(cell[2])) continue;
        const Eigen::Quaterniond q(std::stod(cell[6]), std::stod(cell[7]), std::stod(cell[8]),
                                   std::stod(cell[9]));
        boxes.push_back({static_cast<std::size_t>(sweep - sweeps.begin()),
                         {std::stod(cell[10]), std::stod(cell[11]), std::stod(cell[12])},
                         {std::stod(cell[3]), std::stod(cell[4]), std::stod(cell[5])},
                         yaw_of(q.normalized().toRotationMatrix())});
    }
    return boxes;
}

const std::vector<Sample>& samples() {
    static const std::vector<Sample> list = {
        {"Waymo", kData / "waymo/pvps_one_frame/pvps_data_one_frame.tfrecord", "waymo",
         waymo_boxes},
        {"NuscenesKeyframe", kData / "nuscenes/scene-0061_keyframe_mmdet3d_demo", "nuscenes",
         nuscenes_keyframe_boxes},
        {"NuscenesSeq11", kData / "nuscenes/seq11_lidarseg_boxes_surroundocc", "nuscenes",
         nuscenes_seq11_boxes},
        {"Av2", kData / "argoverse2/sensor_val_7fab2350", "av2", av2_boxes},
    };
    return list;
}

class SampleBoxes : public ::testing::TestWithParam<Sample> {};

TEST_P(SampleBoxes, MatchTheSampleAndEveryMutationIsCaught) {
    const Sample& sample = GetParam();
    if (!fs::exists(sample.input)) {
        GTEST_SKIP() << "the sample is absent (" << sample.input.string()
                     << "): see ../shared/data/SOURCES.md";
    }
    test::TempDir dir;
    io::convert_dataset(sample.dataset, sample.input, dir / "seq");
    const std::size_t frames = io::read_sequence_info(dir / "seq").frame_count;
    const std::vector<core::Track> tracks =
        io::read_boxes(dir / "seq" / "gt" / "boxes.json", frames);
    const std::vector<ExpectedBox> expected = sample.expected();
    ASSERT_FALSE(expected.empty());
    const std::vector<std::string> problems = compare(expected, tracks, frames);
    EXPECT_TRUE(problems.empty()) << problems.size()
                                  << " problems, the first: " << problems.front();
    std::printf("[ measure  ] %s: %zu boxes over %zu frames match the sample\n",
                sample.name.c_str(), expected.size(), frames);
    for (const auto& [what, mutate] : mutations()) {
        std::vector<core::Track> mutated = tracks;
        mutate(mutated);
        EXPECT_FALSE(compare(expected, mutated, frames).empty()) << what << " is not caught";
    }
}

INSTANTIATE_TEST_SUITE_P(RealSamples,
                         SampleBoxes,
                         ::testing::ValuesIn(samples()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace zopp
