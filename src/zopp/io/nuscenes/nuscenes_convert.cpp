// SPDX-License-Identifier: MIT
#include "zopp/io/nuscenes/nuscenes_convert.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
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
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/npy.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_fields.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::nuscenes {
namespace {

constexpr double kDynamicSpeedMps = 0.5;  // same threshold as the Waymo reader
constexpr double kKeyframeRateHz = 2.0;   // nuScenes annotates keyframes at 2 Hz
constexpr const char* kLidarName = "LIDAR_TOP";

// A 3x3 or 4x4 nested list.
Eigen::Matrix4d read_matrix(const JsonField& field, int rows) {
    if (field.array_size() != static_cast<std::size_t>(rows)) {
        field.fail("expected a " + std::to_string(rows) + "x" + std::to_string(rows) + " matrix");
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < rows; ++r) {
        const std::vector<double> row =
            field.at(static_cast<std::size_t>(r)).numbers(static_cast<std::size_t>(rows));
        for (int c = 0; c < rows; ++c)
            m(r, c) = row[static_cast<std::size_t>(c)];
    }
    return m;
}

core::SE3 read_rigid(const JsonField& field) {
    const Eigen::Matrix4d m = read_matrix(field, 4);
    if (!core::check_rigid(m, 1e-5).ok) field.fail("not a rigid transform");
    return core::SE3::from_matrix(m);
}

// nuScenes translation + quaternion (w, x, y, z) records (calibrated_sensor, ego_pose).
core::SE3 read_quaternion_pose(const JsonField& field) {
    const std::vector<double> q = field["rotation"].numbers(4);
    const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
    if (std::abs(quaternion.norm() - 1.0) > 1e-4) field["rotation"].fail("not a unit quaternion");
    return {quaternion.normalized().toRotationMatrix(), field["translation"].vector3()};
}

// x, y, z, intensity from float32 records of `stride` values (the .pcd.bin has 5: x, y, z,
// intensity, ring), mapped from the LiDAR frame to the vehicle frame.
core::PointCloud lidar_to_vehicle(const std::filesystem::path& file,
                                  const std::vector<float>& values,
                                  std::size_t stride,
                                  const core::SE3& T_vehicle_lidar) {
    if (values.empty() || values.size() % stride != 0) {
        throw InputError(file, "expected float32 records of " + std::to_string(stride) + " values");
    }
    core::PointCloud cloud;
    cloud.points.reserve(values.size() / stride);
    for (std::size_t i = 0; i < values.size(); i += stride) {
        const Eigen::Vector3d p =
            T_vehicle_lidar * Eigen::Vector3f(values[i], values[i + 1], values[i + 2]);
        cloud.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(p.z()), values[i + 3]});
    }
    if (core::first_non_finite(cloud.points) != cloud.size()) {
        throw InputError(file, "a point is not finite");
    }
    return cloud;
}

// A file the sample names (img_path, lidar_path, files.pc): relative, inside the sample folder.
// An absolute path or a ".." would read (and copy into the output) a file from elsewhere.
std::filesystem::path sample_file(const std::filesystem::path& input, const JsonField& field) {
    const std::filesystem::path relative(field.nonempty_string());
    if (relative.is_absolute() || std::any_of(relative.begin(), relative.end(),
                                              [](const auto& part) { return part == ".."; })) {
        field.fail("\"" + relative.string() + "\" is not a path inside the sample folder");
    }
    return input / relative;
}

NpyArray read_npy(const std::filesystem::path& file) {
    try {
        return decode_npy(read_file_bytes(file));
    } catch (const std::invalid_argument& error) {
        throw InputError(file, error.what());
    }
}

// ---- mmdetection3d info layout (scene-0061 keyframe) ----------------------------------------

void convert_mmdet3d(const std::filesystem::path& input,
                     const std::filesystem::path& out,
                     const ConvertProgress& progress) {
    const std::filesystem::path info_path = input / "derived" / "info.json";
    const Json document = load_json_file(info_path, "");
    const JsonField root = root_field(info_path, document);
    const JsonField categories = root["metainfo"]["categories"];
    std::map<std::uint64_t, std::string> category_names;
    for (const auto& [name, id] : categories.json().items()) {
        category_names[categories[name].unsigned_integer()] = name;
        (void)id;
    }
    const JsonField samples = root["data_list"];
    if (samples.array_size() == 0) samples.fail("no samples");

    core::SequenceInfo info;
    info.frame_rate_hz = kKeyframeRateHz;
    info.frame_count = samples.array_size();
    std::vector<core::FramePose> poses;
    std::vector<core::Track> tracks;
    std::vector<std::string> camera_names;
    for (std::size_t index = 0; index < samples.array_size(); ++index) {
        const JsonField sample = samples.at(index);
        const JsonField lidar = sample["lidar_points"];
        const core::SE3 T_vehicle_lidar = read_rigid(lidar["lidar2ego"]);
        if (index == 0) {
            info.name = "nuscenes-" + sample["token"].string();
            info.lidars.push_back({kLidarName, T_vehicle_lidar});
            const JsonField images = sample["images"];
            std::set<std::string> seen;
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
        } else if (!T_vehicle_lidar.is_approx(info.lidars[0].T_vehicle_lidar, 1e-6)) {
            lidar["lidar2ego"].fail(
                "differs from the first sample's: one sequence, one calibration");
        }
        core::FramePose pose;
        pose.index = index;
        pose.timestamp_s = sample["timestamp"].number();
        pose.T_world_vehicle = read_rigid(sample["ego2global"]);
        if (!poses.empty() && !(pose.timestamp_s > poses.back().timestamp_s)) {
            sample["timestamp"].fail("not after the previous sample's");
        }
        poses.push_back(pose);

        const std::filesystem::path lidar_path = sample_file(input, lidar["lidar_path"]);
        const std::size_t stride = lidar["num_pts_feats"].unsigned_integer(64);
        if (stride < 4) lidar["num_pts_feats"].fail("expected at least 4 (x, y, z, intensity)");
        const std::vector<std::uint8_t> raw = read_file_bytes(lidar_path);
        std::vector<float> values(raw.size() / sizeof(float));
        if (raw.size() % sizeof(float) != 0) throw InputError(lidar_path, "not float32 records");
        std::memcpy(values.data(), raw.data(), raw.size());
        write_lidar_file(lidar_file(out, index, kLidarName),
                         lidar_to_vehicle(lidar_path, values, stride, T_vehicle_lidar));
        for (const std::string& name : camera_names) {
            const std::filesystem::path image =
                sample_file(input, sample["images"][name]["img_path"]);
            write_file_atomic(frame_folder(out, index) / (name + ".jpg"), read_file_bytes(image));
        }

        // Boxes: [x, y, z, l, w, h, yaw] in the LIDAR_TOP frame, z at the box centre, yaw
        // counter-clockwise from LiDAR +x. The info carries no instance tokens, so every box is
        // its own track.
        const JsonField instances = sample["instances"];
        for (std::size_t i = 0; i < instances.array_size(); ++i) {
            const JsonField instance = instances.at(i);
            const auto label = instance["bbox_label_3d"].json();
            if (!label.is_number_integer() || label.get<long long>() < 0) continue;  // ignored
            const auto name = category_names.find(label.get<std::uint64_t>());
            if (name == category_names.end()) instance["bbox_label_3d"].fail("unknown category");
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
        report(progress, static_cast<double>(index + 1) / static_cast<double>(info.frame_count));
    }
    write_sequence_info(out, info);
    write_poses(out, poses);
    write_boxes(out / "gt" / "boxes.json", tracks);
}

// ---- SurroundOcc keyframe layout (seq11) -----------------------------------------------------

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
    std::vector<core::Track> tracks;
    std::map<std::string, std::size_t> track_of_token;
    std::vector<double> first_seen_s;
    std::vector<Eigen::Vector3d> first_world;  // centre at first sight, for the motion state
    std::vector<double> max_displacement_speed;
    for (std::size_t index = 0; index < frames.array_size(); ++index) {
        const JsonField frame = frames.at(index);
        const core::SE3 T_vehicle_lidar = read_quaternion_pose(frame["lidar_calibrated_sensor"]);
        if (index == 0) {
            info.lidars.push_back({kLidarName, T_vehicle_lidar});
        } else if (!T_vehicle_lidar.is_approx(info.lidars[0].T_vehicle_lidar, 1e-6)) {
            frame["lidar_calibrated_sensor"].fail(
                "differs from frame 0's: one sequence, one calibration");
        }
        const JsonField ego = frame["ego_pose"];
        core::FramePose pose;
        pose.index = index;
        pose.timestamp_s = static_cast<double>(ego["timestamp"].unsigned_integer()) * 1e-6;
        pose.T_world_vehicle = read_quaternion_pose(ego);
        if (!poses.empty() && !(pose.timestamp_s > poses.back().timestamp_s)) {
            ego["timestamp"].fail("not after the previous frame's");
        }
        poses.push_back(pose);

        // Points: pc/pcN.npy float32 (N, 4) x, y, z, intensity in the LIDAR_TOP frame.
        const std::filesystem::path pc_path = sample_file(input, frame["files"]["pc"]);
        const NpyArray pc = read_npy(pc_path);
        if (pc.descr != "<f4" || pc.shape.size() != 2 || pc.shape[1] != 4) {
            throw InputError(pc_path, "expected a float32 (N, 4) array");
        }
        const core::PointCloud cloud =
            lidar_to_vehicle(pc_path, pc.as<float>(), 4, T_vehicle_lidar);
        write_lidar_file(lidar_file(out, index, kLidarName), cloud);

        // Boxes: mmdet3d-v0 [x, y, z_bottom, w, l, h, rz] in the LIDAR_TOP frame; the length axis
        // (direction of travel) is at rz - pi/2 (SOURCES.md, checked against track motion). The
        // stored boxes are nuScenes' own enlarged by SurroundOcc (annotated_box_lidar undoes it).
        const JsonField boxes = frame["boxes"];
        std::vector<std::pair<core::Box3, std::uint32_t>> frame_boxes;  // for point instances
        for (std::size_t i = 0; i < boxes.array_size(); ++i) {
            const JsonField entry = boxes.at(i);
            const core::ClassId class_id = class_of_lidarseg16(
                static_cast<unsigned>(entry["category16"].unsigned_integer(255)));
            if (!core::is_thing(class_id)) continue;  // noise, stuff
            const core::Box3 stored_lidar = stored_box_lidar(entry["mmdet3d_v0_box"].numbers(7));
            const core::Box3 box =
                core::transform_box(T_vehicle_lidar, annotated_box_lidar(stored_lidar));
            const std::string token = entry["instance_token"].nonempty_string();
            auto [it, inserted] = track_of_token.emplace(token, tracks.size());
            const Eigen::Vector3d world = pose.T_world_vehicle * box.center;
            if (inserted) {
                core::Track track;
                track.id = static_cast<std::uint32_t>(tracks.size() + 1);
                track.class_id = class_id;
                tracks.push_back(track);
                first_seen_s.push_back(pose.timestamp_s);
                first_world.push_back(world);
                max_displacement_speed.push_back(0.0);
            }
            core::Track& track = tracks[it->second];
            if (!track.boxes.empty() && track.boxes.back().frame == index) {
                entry["instance_token"].fail("the same instance twice in one frame");
            }
            core::TrackBox track_box;
            track_box.frame = index;
            track_box.box = box;
            const core::PointInBox inside(box);
            for (std::size_t p = 0; p < cloud.size(); ++p) {
                if (inside(cloud.xyz(p).cast<double>())) ++track_box.num_points;
            }
            track.boxes.push_back(track_box);
            const double dt = pose.timestamp_s - first_seen_s[it->second];
            if (dt > 0.0) {
                const double speed = (world - first_world[it->second]).head<2>().norm() / dt;
                max_displacement_speed[it->second] =
                    std::max(max_displacement_speed[it->second], speed);
            }
            // Point instances: the stored (enlarged) box, as SurroundOcc assigned them: lidarseg
            // already says which points are a thing, and 1.5% of them lie outside even these.
            frame_boxes.emplace_back(core::transform_box(T_vehicle_lidar, stored_lidar), track.id);
        }

        // Per-point labels: pc_seman/pc_seman_N.npy float64 (N, 4), same points, column 3 = the
        // lidarseg 16-class label. Instance ids come from the boxes: a thing point inside a box
        // of a thing track gets that track's id.
        const std::filesystem::path seman_path = sample_file(input, frame["files"]["pc_seman"]);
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
        write_point_labels(out / "gt" / "points" / (frame_stem(index) + ".bin"), labels);
        report(progress, static_cast<double>(index + 1) / static_cast<double>(info.frame_count));
    }
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        tracks[i].motion = max_displacement_speed[i] > kDynamicSpeedMps
                               ? core::MotionState::kDynamic
                               : core::MotionState::kStatic;
    }
    write_sequence_info(out, info, kPointLabelsAnnotated);  // lidarseg classes
    write_poses(out, poses);
    write_boxes(out / "gt" / "boxes.json", tracks);
}

}  // namespace

std::optional<core::ClassId> class_of_detection_name(std::string_view name) {
    using core::ClassId;
    if (name == "car") return ClassId::kCar;
    if (name == "truck") return ClassId::kTruck;
    if (name == "trailer") return ClassId::kOtherVehicle;
    if (name == "bus") return ClassId::kBus;
    if (name == "construction_vehicle") return ClassId::kOtherVehicle;
    if (name == "bicycle") return ClassId::kBicycle;
    if (name == "motorcycle") return ClassId::kMotorcycle;
    if (name == "pedestrian") return ClassId::kPedestrian;
    if (name == "traffic_cone") return ClassId::kConstructionCone;
    if (name == "barrier") return ClassId::kBarrier;
    return std::nullopt;
}

core::ClassId class_of_lidarseg16(unsigned id) {
    using core::ClassId;
    static const std::array<ClassId, 17> table = {
        ClassId::kUnlabeled,         // 0 noise / ignore
        ClassId::kBarrier,           // 1 barrier
        ClassId::kBicycle,           // 2 bicycle
        ClassId::kBus,               // 3 bus
        ClassId::kCar,               // 4 car
        ClassId::kOtherVehicle,      // 5 construction_vehicle
        ClassId::kMotorcycle,        // 6 motorcycle
        ClassId::kPedestrian,        // 7 pedestrian
        ClassId::kConstructionCone,  // 8 traffic_cone
        ClassId::kOtherVehicle,      // 9 trailer
        ClassId::kTruck,             // 10 truck
        ClassId::kRoad,              // 11 driveable_surface
        ClassId::kOtherGround,       // 12 other_flat
        ClassId::kSidewalk,          // 13 sidewalk
        ClassId::kWalkable,          // 14 terrain (grass, soil: Waymo's "walkable")
        ClassId::kBuilding,          // 15 manmade
        ClassId::kVegetation,        // 16 vegetation
    };
    return id < table.size() ? table[id] : ClassId::kUnlabeled;
}

void convert_nuscenes(const std::filesystem::path& input,
                      const std::filesystem::path& out,
                      const ConvertProgress& progress) {
    if (std::filesystem::is_regular_file(input / "derived" / "info.json")) {
        convert_mmdet3d(input, out, progress);
    } else if (std::filesystem::is_regular_file(input / "derived" / "frames.json")) {
        convert_keyframes(input, out, progress);
    } else {
        throw InputError(input,
                         "not a nuScenes sample folder: expected derived/info.json "
                         "(mmdetection3d info) or derived/frames.json (keyframes)");
    }
}

}  // namespace zopp::io::nuscenes
