// SPDX-License-Identifier: MIT
// nuScenes: the detection and tracking result JSON of the devkit (global frame, size w, l, h,
// rotation quaternion w, x, y, z, velocity vx, vy), one sample per frame with a token of its
// own, and the mmdetection3d info layout (derived/info.json + LiDAR .bin) that zopp's nuScenes
// reader reads back.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/kitti_camera.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::exports {
namespace {

using core::ClassId;

constexpr double kMovingSpeedMps = 0.5;  // the threshold zopp's readers use for "dynamic"

// mmdet3d's order of the ten detection classes (bbox_label_3d).
constexpr const char* kDetectionNames[10] = {
    "car",     "truck",      "trailer",    "bus",          "construction_vehicle",
    "bicycle", "motorcycle", "pedestrian", "traffic_cone", "barrier"};

std::optional<std::string> detection_name(ClassId id) {
    switch (id) {
        case ClassId::kCar:
            return "car";
        case ClassId::kTruck:
            return "truck";
        case ClassId::kBus:
            return "bus";
        case ClassId::kOtherVehicle:
            return "trailer";
        case ClassId::kBicycle:
        case ClassId::kBicyclist:
            return "bicycle";  // nuScenes' bicycle box includes its rider
        case ClassId::kMotorcycle:
        case ClassId::kMotorcyclist:
            return "motorcycle";
        case ClassId::kPedestrian:
            return "pedestrian";
        case ClassId::kConstructionCone:
            return "traffic_cone";
        case ClassId::kBarrier:
            return "barrier";
        default:
            return std::nullopt;  // sign, traffic_light, pole: no nuScenes class
    }
}

// The devkit's tracking classes: the detection classes less construction_vehicle, traffic_cone
// and barrier.
bool is_tracking_name(const std::string& name) {
    return name != "traffic_cone" && name != "barrier" && name != "construction_vehicle";
}

// The attribute the devkit expects for a class (empty for cones and barriers).
std::string attribute_name(const ExportBox& b, const std::string& name) {
    const double speed = b.velocity_world_mps.head<2>().norm();
    const bool dynamic = b.motion == core::MotionState::kDynamic;
    if (name == "pedestrian")
        return speed > kMovingSpeedMps ? "pedestrian.moving" : "pedestrian.standing";
    if (name == "bicycle" || name == "motorcycle") {
        const bool rider =
            b.class_id == ClassId::kBicyclist || b.class_id == ClassId::kMotorcyclist;
        return rider ? "cycle.with_rider" : "cycle.without_rider";
    }
    if (name == "traffic_cone" || name == "barrier") return "";
    if (!dynamic) return "vehicle.parked";
    return speed > kMovingSpeedMps ? "vehicle.moving" : "vehicle.stopped";
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t hash) {
    for (const char c : text) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ULL;
    }
    return hash;
}

}  // namespace

std::string sample_token(const std::string& sequence_name, std::size_t frame) {
    const std::string key = sequence_name + "/" + std::to_string(frame);
    return format_text("%016llx%016llx",
                       static_cast<unsigned long long>(fnv1a(key, 14695981039346656037ULL)),
                       static_cast<unsigned long long>(fnv1a(key, 0x9E3779B97F4A7C15ULL)));
}

namespace {

Json result_box(const ExportBox& b,
                const core::FramePose& pose,
                const std::string& token,
                const std::string& name,
                bool tracking) {
    const WorldBox w = to_world(b, pose);
    // Upright in the global frame (nuScenes boxes have yaw only): the quaternion of w.yaw_rad.
    const double half = w.yaw_rad / 2.0;
    Json box = {{"sample_token", token},
                {"translation", {w.center.x(), w.center.y(), w.center.z()}},
                {"size", {b.box.size.y(), b.box.size.x(), b.box.size.z()}},
                {"rotation", {std::cos(half), 0.0, 0.0, std::sin(half)}},
                {"velocity", {b.velocity_world_mps.x(), b.velocity_world_mps.y()}}};
    if (tracking) {
        box["tracking_name"] = name;
        box["tracking_score"] = b.score;
        box["tracking_id"] = std::to_string(b.track_id);
    } else {
        box["detection_name"] = name;
        box["detection_score"] = b.score;
        box["attribute_name"] = attribute_name(b, name);
    }
    return box;
}

Json results_document(const ExportRun& run, bool tracking) {
    Json results = Json::object();
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        const std::string token = sample_token(run.info.name, f);
        Json boxes = Json::array();  // every sample present, with or without boxes
        for (const ExportBox& b : run.frames[f]) {
            const std::optional<std::string> name = detection_name(b.class_id);
            if (!name || (tracking && !is_tracking_name(*name))) continue;
            boxes.push_back(result_box(b, run.poses[f], token, *name, tracking));
        }
        results[token] = std::move(boxes);
    }
    const Json meta = {{"use_camera", false},
                       {"use_lidar", true},
                       {"use_radar", false},
                       {"use_map", false},
                       {"use_external", false}};
    return {{"meta", meta}, {"results", results}};
}

Json samples_document(const ExportRun& run) {
    Json samples = Json::array();
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        samples.push_back({{"token", sample_token(run.info.name, f)},
                           {"frame", f},
                           {"timestamp", std::llround(run.poses[f].timestamp_s * 1e6)}});
    }
    return {{"scene_name", run.info.name}, {"samples", samples}};
}

// derived/info.json (mmdet3d info v1.1 as JSON) and samples/LIDAR_TOP/NNNNNN.bin. The info's
// LiDAR frame is KITTI's Velodyne frame (the vehicle frame raised 1.73 m, vehicle axes; its
// lidar2ego says so), so that the scans are the same files as the KITTI exports' (hard links
// when exported together); bbox_3d = [x, y, z_centre, l, w, h, yaw] in it.
void write_mmdet3d(const ExportRun& run, const Out& out, const ExportProgress& progress) {
    const core::SE3 T_lidar_vehicle = T_velo_vehicle();
    const core::SE3 T_vehicle_lidar = T_lidar_vehicle.inverse();
    Json categories = Json::object();
    for (int i = 0; i < 10; ++i)
        categories[kDetectionNames[i]] = i;
    Json data_list = Json::array();
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        Json instances = Json::array();
        for (const ExportBox& b : run.frames[f]) {
            const std::optional<std::string> name = detection_name(b.class_id);
            if (!name) continue;
            int label = 0;
            while (*name != kDetectionNames[label])
                ++label;
            const core::Box3 box = core::transform_box(T_lidar_vehicle, b.box);
            const Eigen::Vector3d v = velocity_in_vehicle(b, run.poses[f]);
            instances.push_back({{"bbox_3d",
                                  {box.center.x(), box.center.y(), box.center.z(), box.size.x(),
                                   box.size.y(), box.size.z(), box.heading_rad}},
                                 {"bbox_label_3d", label},
                                 {"velocity", {v.x(), v.y()}},
                                 {"num_lidar_pts", b.num_points}});
        }
        data_list.push_back({{"token", sample_token(run.info.name, f)},
                             {"timestamp", run.poses[f].timestamp_s},
                             {"ego2global", matrix_to_json(run.poses[f].T_world_vehicle.matrix())},
                             {"lidar_points",
                              {{"lidar_path", "samples/LIDAR_TOP/" + frame_stem(f) + ".bin"},
                               {"num_pts_feats", 4},
                               {"lidar2ego", matrix_to_json(T_vehicle_lidar.matrix())}}},
                             {"images", Json::object()},
                             {"instances", instances}});
    }
    write_export_json(out / "derived" / "info.json",
                      {{"metainfo", {{"categories", categories}, {"dataset", "nuscenes"}}},
                       {"data_list", data_list}});
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        write_velodyne_scan(run, f, out / "samples" / "LIDAR_TOP" / (frame_stem(f) + ".bin"));
    });
}

}  // namespace

void write_nuscenes(const ExportRun& run,
                    const ExportOptions&,
                    const Out& out,
                    const ExportProgress& progress) {
    write_export_json(out / "results_detection.json", results_document(run, false));
    write_export_json(out / "results_tracking.json", results_document(run, true));
    write_export_json(out / "samples.json", samples_document(run));
    write_mmdet3d(run, out / "mmdet3d", progress);
}

}  // namespace zopp::io::exports
