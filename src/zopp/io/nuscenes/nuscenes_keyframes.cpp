// SPDX-License-Identifier: MIT
// The SurroundOcc keyframe layout (seq11): derived/frames.json with pc/ and pc_seman/ (LiDAR,
// lidarseg labels, boxes with instance tokens, lidar->ego calibration and ego poses).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "zopp/core/angle.hpp"
#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/lidar_models.hpp"
#include "zopp/io/nuscenes/nuscenes_common.hpp"
#include "zopp/io/nuscenes/nuscenes_convert.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::nuscenes::detail {
namespace {

// SurroundOcc's occupancy generator (weiyithu/SurroundOcc,
// tools/generate_occupancy_nuscenes/generate_occupancy_nuscenes.py) stores each nuScenes box
// "slightly expanded to wrap all object points": wlh x 1.1 and the bottom 0.1 m lower. Its
// example sequence carries those boxes, which the data confirm: every stored size / 1.1 has the
// 3 decimals of nuScenes' annotations (the stored sizes have 4), and the centre (z_bottom + 0.1
// + h / 2.2) moved to the global frame has 3 decimals in x, y and z (mean residual 0.0005 mm,
// 0.2-0.4 mm for any other offset). The truth is nuScenes' box, so both are undone.
constexpr double kSurroundOccScale = 1.1;
constexpr double kSurroundOccDrop_m = 0.1;

// The stored box as it is (LIDAR_TOP frame): what SurroundOcc's points-in-box test used.
core::Box3 stored_box_lidar(const std::vector<double>& b) {
    core::Box3 box_lidar;
    box_lidar.center = {b[0], b[1], b[2] + b[5] / 2.0};
    box_lidar.size = {b[4], b[3], b[5]};
    box_lidar.heading_rad = core::wrap_angle_rad(b[6] - std::numbers::pi / 2.0);
    return box_lidar;
}

// nuScenes' annotated box inside a stored one: the size shrunk back, the bottom raised back.
core::Box3 annotated_box_lidar(const core::Box3& stored) {
    core::Box3 box = stored;
    box.size = stored.size / kSurroundOccScale;
    const double bottom_m = stored.center.z() - stored.size.z() / 2.0 + kSurroundOccDrop_m;
    box.center.z() = bottom_m + box.size.z() / 2.0;
    return box;
}

// The tracks by instance token, and what decides their motion state.
struct KeyframeTracks {
    std::vector<core::Track> tracks;
    std::map<std::string, std::size_t> track_of_token;
    std::vector<double> first_seen_s;
    std::vector<Eigen::Vector3d> first_world;  // centre at first sight, for the motion state
    std::vector<double> max_displacement_speed;
};

// A stored box (vehicle frame) and the track it belongs to, for the point instances.
using FrameBoxes = std::vector<std::pair<core::Box3, std::uint32_t>>;

core::FramePose read_pose(const JsonField& frame,
                          std::size_t index,
                          const std::vector<core::FramePose>& poses) {
    const JsonField ego = frame["ego_pose"];
    core::FramePose pose;
    pose.index = index;
    pose.timestamp_s = static_cast<double>(ego["timestamp"].unsigned_integer()) * 1e-6;
    pose.T_world_vehicle = read_quaternion_pose(ego);
    if (!poses.empty() && !(pose.timestamp_s > poses.back().timestamp_s)) {
        ego["timestamp"].fail("not after the previous frame's");
    }
    return pose;
}

// Points: pc/pcN.npy float32 (N, 4) x, y, z, intensity in the LIDAR_TOP frame.
core::PointCloud read_points(const std::filesystem::path& pc_path,
                             const core::SE3& T_vehicle_lidar) {
    const NpyArray pc = read_npy(pc_path);
    if (pc.descr != "<f4" || pc.shape.size() != 2 || pc.shape[1] != 4) {
        throw InputError(pc_path, "expected a float32 (N, 4) array");
    }
    return lidar_to_vehicle(pc_path, pc.as<float>(), 4, T_vehicle_lidar);
}

// The box's track (opened at the token's first sight) and its highest displacement speed.
core::Track& track_of(const JsonField& entry,
                      core::ClassId class_id,
                      const Eigen::Vector3d& world,
                      double timestamp_s,
                      KeyframeTracks& kt) {
    const std::string token = entry["instance_token"].nonempty_string();
    auto [it, inserted] = kt.track_of_token.emplace(token, kt.tracks.size());
    if (inserted) {
        core::Track track;
        track.id = static_cast<std::uint32_t>(kt.tracks.size() + 1);
        track.class_id = class_id;
        kt.tracks.push_back(track);
        kt.first_seen_s.push_back(timestamp_s);
        kt.first_world.push_back(world);
        kt.max_displacement_speed.push_back(0.0);
    }
    const double dt = timestamp_s - kt.first_seen_s[it->second];
    if (dt > 0.0) {
        const double speed = (world - kt.first_world[it->second]).head<2>().norm() / dt;
        kt.max_displacement_speed[it->second] =
            std::max(kt.max_displacement_speed[it->second], speed);
    }
    return kt.tracks[it->second];
}

// Boxes: mmdet3d-v0 [x, y, z_bottom, w, l, h, rz] in the LIDAR_TOP frame; the length axis
// (direction of travel) is at rz - pi/2 (SOURCES.md, checked against track motion). The
// stored boxes are nuScenes' own enlarged by SurroundOcc (annotated_box_lidar undoes it).
FrameBoxes add_boxes(const JsonField& frame,
                     const core::FramePose& pose,
                     const core::SE3& T_vehicle_lidar,
                     const core::PointCloud& cloud,
                     KeyframeTracks& kt) {
    const JsonField boxes = frame["boxes"];
    FrameBoxes frame_boxes;
    for (std::size_t i = 0; i < boxes.array_size(); ++i) {
        const JsonField entry = boxes.at(i);
        const core::ClassId class_id =
            class_of_lidarseg16(static_cast<unsigned>(entry["category16"].unsigned_integer(255)));
        if (!core::is_thing(class_id)) continue;  // noise, stuff
        const core::Box3 stored_lidar = stored_box_lidar(entry["mmdet3d_v0_box"].numbers(7));
        const core::Box3 box =
            core::transform_box(T_vehicle_lidar, annotated_box_lidar(stored_lidar));
        const Eigen::Vector3d world = pose.T_world_vehicle * box.center;
        core::Track& track = track_of(entry, class_id, world, pose.timestamp_s, kt);
        if (!track.boxes.empty() && track.boxes.back().frame == pose.index) {
            entry["instance_token"].fail("the same instance twice in one frame");
        }
        core::TrackBox track_box;
        track_box.frame = pose.index;
        track_box.box = box;
        const core::PointInBox inside(box);
        for (std::size_t p = 0; p < cloud.size(); ++p) {
            if (inside(cloud.xyz(p).cast<double>())) ++track_box.num_points;
        }
        track.boxes.push_back(track_box);
        // Point instances: the stored (enlarged) box, as SurroundOcc assigned them: lidarseg
        // already says which points are a thing, and 1.5% of them lie outside even these.
        frame_boxes.emplace_back(core::transform_box(T_vehicle_lidar, stored_lidar), track.id);
    }
    return frame_boxes;
}

// Per-point labels: pc_seman/pc_seman_N.npy float64 (N, 4), same points, column 3 = the
// lidarseg 16-class label. Instance ids come from the boxes: a thing point inside a box
// of a thing track gets that track's id.
std::vector<core::PointLabel> point_labels(const std::filesystem::path& seman_path,
                                           const std::filesystem::path& pc_path,
                                           const core::PointCloud& cloud,
                                           const FrameBoxes& frame_boxes) {
    const NpyArray seman = read_npy(seman_path);
    if (seman.descr != "<f8" || seman.shape.size() != 2 || seman.shape[1] != 4 ||
        seman.shape[0] != cloud.size()) {
        throw InputError(seman_path, "expected a float64 (" + std::to_string(cloud.size()) +
                                         ", 4) array (one row per point of " +
                                         pc_path.filename().string() + ")");
    }
    const std::vector<double> labels16 = seman.as<double>();
    std::vector<core::PointLabel> labels(cloud.size());
    std::vector<core::PointInBox> testers;
    for (const auto& [box, id] : frame_boxes)
        testers.emplace_back(box);
    for (std::size_t p = 0; p < cloud.size(); ++p) {
        const double value = labels16[p * 4 + 3];
        if (!(value >= 0.0 && value <= 16.0) || value != std::floor(value)) {
            throw InputError(seman_path, "row " + std::to_string(p) + ": label " +
                                             number_text(value) + " is not a class 0..16");
        }
        const core::ClassId class_id = class_of_lidarseg16(static_cast<unsigned>(value));
        labels[p].class_id = static_cast<std::uint16_t>(class_id);
        if (!core::is_thing(class_id)) continue;
        const Eigen::Vector3d point = cloud.xyz(p).cast<double>();
        for (std::size_t b = 0; b < testers.size(); ++b) {
            if (testers[b](point)) {
                labels[p].instance_id = frame_boxes[b].second;
                break;
            }
        }
    }
    return labels;
}

}  // namespace

void convert_keyframes(const std::filesystem::path& input,
                       const std::filesystem::path& out,
                       const ConvertProgress& progress) {
    const std::filesystem::path frames_path = input / "derived" / "frames.json";
    const Json document = load_json_file(frames_path, "");
    const JsonField frames = root_field(frames_path, document)["frames"];
    if (frames.array_size() == 0) frames.fail("no frames");

    core::SequenceInfo info;
    info.name = "nuscenes-" + input.filename().string();
    info.frame_rate_hz = kKeyframeRateHz;
    info.frame_count = frames.array_size();
    std::vector<core::FramePose> poses;
    KeyframeTracks kt;
    for (std::size_t index = 0; index < frames.array_size(); ++index) {
        const JsonField frame = frames.at(index);
        const core::SE3 T_vehicle_lidar = read_quaternion_pose(frame["lidar_calibrated_sensor"]);
        if (index == 0) {
            info.lidars.push_back({kLidarName, T_vehicle_lidar, hdl32e_beam_elevations_deg()});
        } else if (!T_vehicle_lidar.is_approx(info.lidars[0].T_vehicle_lidar, 1e-6)) {
            frame["lidar_calibrated_sensor"].fail(
                "differs from frame 0's: one sequence, one calibration");
        }
        const core::FramePose pose = read_pose(frame, index, poses);
        poses.push_back(pose);
        const std::filesystem::path pc_path = sample_file(input, frame["files"]["pc"]);
        const core::PointCloud cloud = read_points(pc_path, T_vehicle_lidar);
        write_lidar_file(lidar_file(out, index, kLidarName), cloud);
        const FrameBoxes frame_boxes = add_boxes(frame, pose, T_vehicle_lidar, cloud, kt);
        const std::filesystem::path seman_path = sample_file(input, frame["files"]["pc_seman"]);
        write_point_labels(out / "gt" / "points" / (frame_stem(index) + ".bin"),
                           point_labels(seman_path, pc_path, cloud, frame_boxes));
        report(progress, static_cast<double>(index + 1) / static_cast<double>(info.frame_count));
    }
    for (std::size_t i = 0; i < kt.tracks.size(); ++i) {
        kt.tracks[i].motion = kt.max_displacement_speed[i] > kDynamicSpeedMps
                                  ? core::MotionState::kDynamic
                                  : core::MotionState::kStatic;
    }
    write_sequence_info(out, info, kPointLabelsAnnotated);  // lidarseg classes
    write_poses(out, poses);
    write_boxes(out / "gt" / "boxes.json", kt.tracks);
}

}  // namespace zopp::io::nuscenes::detail
