// SPDX-License-Identifier: MIT
// The mmdetection3d info layout (scene-0061 keyframe): derived/info.json, the info-v1.1 pickle as
// JSON, beside the camera JPEGs and LIDAR_TOP .pcd.bin files.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "zopp/core/angle.hpp"
#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/lidar_models.hpp"
#include "zopp/io/nuscenes/nuscenes_common.hpp"
#include "zopp/io/nuscenes/nuscenes_convert.hpp"
#include "zopp/io/sequence_fields.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::nuscenes::detail {
namespace {

using CategoryNames = std::map<std::uint64_t, std::string>;

CategoryNames category_names(const JsonField& categories) {
    CategoryNames names;
    for (const auto& [name, id] : categories.json().items()) {
        names[categories[name].unsigned_integer()] = name;
        (void)id;
    }
    return names;
}

// The first sample fixes the sequence: its name, the LiDAR and the cameras.
void start_sequence(const std::filesystem::path& input,
                    const JsonField& sample,
                    const core::SE3& T_vehicle_lidar,
                    core::SequenceInfo& info) {
    info.name = "nuscenes-" + sample["token"].string();
    info.lidars.push_back({kLidarName, T_vehicle_lidar, hdl32e_beam_elevations_deg()});
    const JsonField images = sample["images"];
    std::set<std::string> seen;
    std::vector<std::string> camera_names;
    for (const auto& [name, unused] : images.json().items()) {
        (void)unused;
        // Camera names become file names in the output: "../x" must not write outside it.
        check_sensor_name(images[name], name, seen);
        camera_names.push_back(name);
    }
    for (const std::string& name : camera_names) {
        const JsonField camera = images[name];
        const Eigen::Matrix4d K = read_matrix(camera["cam2img"], 3);
        // nuScenes images are rectified (no distortion) and its camera frames already
        // use OpenCV axes; the image size is read from the JPEG itself.
        const core::Image8 image =
            read_image8(sample_file(input, camera["img_path"]), /*grey=*/true);
        info.cameras.push_back({name,
                                core::PinholeCamera(image.width_px, image.height_px,
                                                    {K(0, 0), K(1, 1), K(0, 2), K(1, 2)}),
                                read_rigid(camera["cam2ego"])});
    }
}

core::FramePose read_pose(const JsonField& sample,
                          std::size_t index,
                          const std::vector<core::FramePose>& poses) {
    core::FramePose pose;
    pose.index = index;
    pose.timestamp_s = sample["timestamp"].number();
    pose.T_world_vehicle = read_rigid(sample["ego2global"]);
    if (!poses.empty() && !(pose.timestamp_s > poses.back().timestamp_s)) {
        sample["timestamp"].fail("not after the previous sample's");
    }
    return pose;
}

// The LiDAR file (vehicle frame) and every camera's JPEG, bytes unchanged.
void write_sensors(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const JsonField& sample,
                   std::size_t index,
                   const core::SE3& T_vehicle_lidar,
                   const core::SequenceInfo& info) {
    const JsonField lidar = sample["lidar_points"];
    const std::filesystem::path lidar_path = sample_file(input, lidar["lidar_path"]);
    const std::size_t stride = lidar["num_pts_feats"].unsigned_integer(64);
    if (stride < 4) lidar["num_pts_feats"].fail("expected at least 4 (x, y, z, intensity)");
    const std::vector<std::uint8_t> raw = read_file_bytes(lidar_path);
    std::vector<float> values(raw.size() / sizeof(float));
    if (raw.size() % sizeof(float) != 0) throw InputError(lidar_path, "not float32 records");
    std::memcpy(values.data(), raw.data(), raw.size());
    write_lidar_file(lidar_file(out, index, kLidarName),
                     lidar_to_vehicle(lidar_path, values, stride, T_vehicle_lidar));
    for (const core::CameraSensor& camera : info.cameras) {
        const std::filesystem::path image =
            sample_file(input, sample["images"][camera.name]["img_path"]);
        write_file_atomic(frame_folder(out, index) / (camera.name + ".jpg"),
                          read_file_bytes(image));
    }
}

// Boxes: [x, y, z, l, w, h, yaw] in the LIDAR_TOP frame, z at the box centre, yaw
// counter-clockwise from LiDAR +x. The info carries no instance tokens, so every box is
// its own track.
void add_instances(const JsonField& sample,
                   std::size_t index,
                   const CategoryNames& names,
                   const core::SE3& T_vehicle_lidar,
                   std::vector<core::Track>& tracks) {
    const JsonField instances = sample["instances"];
    for (std::size_t i = 0; i < instances.array_size(); ++i) {
        const JsonField instance = instances.at(i);
        const auto label = instance["bbox_label_3d"].json();
        if (!label.is_number_integer() || label.get<long long>() < 0) continue;  // ignored
        const auto name = names.find(label.get<std::uint64_t>());
        if (name == names.end()) instance["bbox_label_3d"].fail("unknown category");
        const std::optional<core::ClassId> class_id = class_of_detection_name(name->second);
        if (!class_id) continue;  // not a nuScenes detection class
        const std::vector<double> b = instance["bbox_3d"].numbers(7);
        core::Box3 box_lidar;
        box_lidar.center = {b[0], b[1], b[2]};
        box_lidar.size = {b[3], b[4], b[5]};
        box_lidar.heading_rad = core::wrap_angle_rad(b[6]);
        core::TrackBox box;
        box.frame = index;
        box.box = core::transform_box(T_vehicle_lidar, box_lidar);
        box.num_points =
            static_cast<std::uint32_t>(instance["num_lidar_pts"].unsigned_integer(UINT32_MAX));
        core::Track track;
        track.id = static_cast<std::uint32_t>(tracks.size() + 1);
        track.class_id = *class_id;
        double speed = 0.0;
        const Json& velocity = instance["velocity"].json();
        if (velocity.is_array() && velocity.size() == 2 && velocity[0].is_number() &&
            velocity[1].is_number()) {
            speed = std::hypot(velocity[0].get<double>(), velocity[1].get<double>());
        }
        track.motion =
            speed > kDynamicSpeedMps ? core::MotionState::kDynamic : core::MotionState::kStatic;
        track.boxes.push_back(box);
        tracks.push_back(track);
    }
}

}  // namespace

void convert_mmdet3d(const std::filesystem::path& input,
                     const std::filesystem::path& out,
                     const ConvertProgress& progress) {
    const std::filesystem::path info_path = input / "derived" / "info.json";
    const Json document = load_json_file(info_path, "");
    const JsonField root = root_field(info_path, document);
    const CategoryNames names = category_names(root["metainfo"]["categories"]);
    const JsonField samples = root["data_list"];
    if (samples.array_size() == 0) samples.fail("no samples");

    core::SequenceInfo info;
    info.frame_rate_hz = kKeyframeRateHz;
    info.frame_count = samples.array_size();
    std::vector<core::FramePose> poses;
    std::vector<core::Track> tracks;
    for (std::size_t index = 0; index < samples.array_size(); ++index) {
        const JsonField sample = samples.at(index);
        const JsonField lidar = sample["lidar_points"];
        const core::SE3 T_vehicle_lidar = read_rigid(lidar["lidar2ego"]);
        if (index == 0) {
            start_sequence(input, sample, T_vehicle_lidar, info);
        } else if (!T_vehicle_lidar.is_approx(info.lidars[0].T_vehicle_lidar, 1e-6)) {
            lidar["lidar2ego"].fail(
                "differs from the first sample's: one sequence, one calibration");
        }
        poses.push_back(read_pose(sample, index, poses));
        write_sensors(input, out, sample, index, T_vehicle_lidar, info);
        add_instances(sample, index, names, T_vehicle_lidar, tracks);
        report(progress, static_cast<double>(index + 1) / static_cast<double>(info.frame_count));
    }
    write_sequence_info(out, info);
    write_poses(out, poses);
    write_boxes(out / "gt" / "boxes.json", tracks);
}

}  // namespace zopp::io::nuscenes::detail
