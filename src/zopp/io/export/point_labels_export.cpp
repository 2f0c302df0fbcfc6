// SPDX-License-Identifier: MIT
// Per-point labels of the run (points/NNNNNN.bin), in the order of the frame's LiDAR files:
// - SemanticKITTI: sequences/00/velodyne/NNNNNN.bin (KITTI Velodyne frame), labels/NNNNNN.label
//   (uint32: SemanticKITTI's raw class id in the low 16 bits, moving-* ids for points of a box
//   moving faster than 0.5 m/s; the instance = zopp track id in the high 16 bits), poses.txt
//   (Velodyne poses relative to frame 0, 3x4 row-major per line) and calib.txt (Tr = identity:
//   the poses are the Velodyne's own);
// - nuScenes-lidarseg: lidarseg/<sample token>_lidarseg.bin, uint8 per point, nuScenes' 32
//   general classes (index of category.json).
#include <array>
#include <map>
#include <string>
#include <vector>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/kitti_camera.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::exports {
namespace {

using core::ClassId;
constexpr double kMovingSpeedMps = 0.5;

// SemanticKITTI raw ids (semantic-kitti.yaml), by zopp class id.
constexpr std::array<std::uint16_t, core::kNumClasses> kSemanticKitti = {
    0,   // unlabeled
    10,  // car
    18,  // truck
    13,  // bus
    20,  // other_vehicle -> other-vehicle
    32,  // motorcyclist
    31,  // bicyclist
    30,  // pedestrian -> person
    81,  // sign -> traffic-sign
    99,  // traffic_light -> other-object
    80,  // pole
    99,  // construction_cone -> other-object
    11,  // bicycle
    15,  // motorcycle
    50,  // building
    70,  // vegetation
    71,  // tree_trunk -> trunk
    48,  // curb -> sidewalk (SemanticKITTI labels curbs as sidewalk)
    40,  // road
    60,  // lane_marker -> lane-marking
    49,  // other_ground -> other-ground
    72,  // walkable -> terrain
    48,  // sidewalk
    51,  // barrier -> fence (which includes crash barriers)
};

// The moving-* id of a SemanticKITTI class, or the id itself.
std::uint16_t moving_id(std::uint16_t id) {
    static const std::map<std::uint16_t, std::uint16_t> moving = {
        {10, 252}, {31, 253}, {30, 254}, {32, 255}, {13, 257}, {18, 258}, {20, 259}};
    const auto it = moving.find(id);
    return it == moving.end() ? id : it->second;
}

// nuScenes-lidarseg general class indices, by zopp class id.
constexpr std::array<std::uint8_t, core::kNumClasses> kLidarseg = {
    0,   // unlabeled -> noise
    17,  // car -> vehicle.car
    23,  // truck -> vehicle.truck
    16,  // bus -> vehicle.bus.rigid
    22,  // other_vehicle -> vehicle.trailer (as the detection export)
    21,  // motorcyclist -> vehicle.motorcycle
    14,  // bicyclist -> vehicle.bicycle
    2,   // pedestrian -> human.pedestrian.adult
    28,  // sign -> static.manmade
    28,  // traffic_light -> static.manmade
    28,  // pole -> static.manmade
    12,  // construction_cone -> movable_object.trafficcone
    14,  // bicycle -> vehicle.bicycle
    21,  // motorcycle -> vehicle.motorcycle
    28,  // building -> static.manmade
    30,  // vegetation -> static.vegetation
    30,  // tree_trunk -> static.vegetation
    26,  // curb -> flat.sidewalk
    24,  // road -> flat.driveable_surface
    24,  // lane_marker -> flat.driveable_surface
    25,  // other_ground -> flat.other
    27,  // walkable -> flat.terrain
    26,  // sidewalk -> flat.sidewalk
    9,   // barrier -> movable_object.barrier
};

std::string pose_row(const core::SE3& T) {
    std::string line;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            line += format_text("%.9e ", T.rotation()(r, c));
        line += format_text(r == 2 ? "%.9e" : "%.9e ", T.translation()(r));
    }
    return line + "\n";
}

}  // namespace

std::uint32_t semantickitti_label(const core::PointLabel& label, bool moving) {
    const std::uint16_t id = kSemanticKitti.at(label.class_id);
    return static_cast<std::uint32_t>(moving ? moving_id(id) : id) | (label.instance_id << 16U);
}

std::uint8_t lidarseg_label(const core::PointLabel& label) {
    return kLidarseg.at(label.class_id);
}

void write_semantickitti(const ExportRun& run,
                         const ExportOptions&,
                         const Out& out,
                         const ExportProgress& progress) {
    const Out root = out / "sequences" / "00";
    std::string poses;
    const core::SE3 T_vehicle_velo = T_velo_vehicle().inverse();
    const core::SE3 T_origin = (run.poses.front().T_world_vehicle * T_vehicle_velo).inverse();
    for (const core::FramePose& pose : run.poses)
        poses += pose_row(T_origin * pose.T_world_vehicle * T_vehicle_velo);
    write_export_text(root / "poses.txt", poses);
    const std::string identity = "1 0 0 0 0 1 0 0 0 0 1 0";
    write_export_text(root / "calib.txt", "P0: " + identity + "\nP1: " + identity +
                                              "\nP2: " + identity + "\nP3: " + identity +
                                              "\nTr: " + identity + "\n");
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        const core::PointCloud cloud = run.read_points(f);
        const std::vector<core::PointLabel> labels = run.read_labels(f, cloud.size());
        std::map<std::uint32_t, bool> moving;
        for (const ExportBox& b : run.frames[f]) {
            if (b.track_id > 0xFFFFU) {
                throw InputError(run.run / "boxes.json",
                                 "track id " + std::to_string(b.track_id) +
                                     " does not fit SemanticKITTI's 16-bit instance field");
            }
            moving[b.track_id] = b.velocity_world_mps.head<2>().norm() > kMovingSpeedMps;
        }
        std::vector<std::uint32_t> out_labels(labels.size());
        for (std::size_t i = 0; i < labels.size(); ++i) {
            const auto it = moving.find(labels[i].instance_id);
            core::PointLabel label = labels[i];
            if (label.instance_id > 0xFFFFU) label.instance_id = 0;  // no box: no instance
            out_labels[i] = semantickitti_label(label, it != moving.end() && it->second);
        }
        write_export_records(root / "labels" / (frame_stem(f) + ".label"), out_labels);
        write_velodyne_scan(run, f, root / "velodyne" / (frame_stem(f) + ".bin"), &cloud);
    });
}

void write_lidarseg(const ExportRun& run,
                    const ExportOptions&,
                    const Out& out,
                    const ExportProgress& progress) {
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        std::size_t n = 0;
        for (const core::LidarSensor& lidar : run.info.lidars)
            n += file_size_bytes(lidar_file(run.sequence, f, lidar.name)) / sizeof(core::PointXYZI);
        const std::vector<core::PointLabel> labels = run.read_labels(f, n);
        std::vector<std::uint8_t> bytes(labels.size());
        for (std::size_t i = 0; i < labels.size(); ++i)
            bytes[i] = lidarseg_label(labels[i]);
        write_export_file(out / "lidarseg" / (sample_token(run.info.name, f) + "_lidarseg.bin"),
                          bytes);
    });
}

}  // namespace zopp::io::exports
