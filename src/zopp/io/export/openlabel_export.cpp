// SPDX-License-Identifier: MIT
// ASAM OpenLABEL 1.0: one openlabel.json with the coordinate systems (odom, the vehicle frame,
// every sensor), the streams (LiDARs, cameras with their intrinsics), one object per track and,
// per frame, each object's cuboid [x, y, z, qx, qy, qz, qw, sx, sy, sz] in the vehicle frame
// (centre, quaternion of the yaw, size along the box's own x (length), y (width), z (height)),
// its score, and the vehicle -> odom transform.
#include <cmath>
#include <map>
#include <string>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp::io::exports {
namespace {

constexpr const char* kVehicleFrame = "vehicle-iso8855";
constexpr const char* kWorldFrame = "odom";

Json matrix4x4(const core::SE3& T) {
    Json values = Json::array();
    const Eigen::Matrix4d m = T.matrix();
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            values.push_back(m(r, c));
    return {{"matrix4x4", values}};
}

Json coordinate_systems(const core::SequenceInfo& info) {
    Json children = Json::array();
    Json systems = Json::object();
    for (const core::LidarSensor& l : info.lidars) {
        children.push_back(l.name);
        systems[l.name] = {{"type", "sensor_cs"},
                           {"parent", kVehicleFrame},
                           {"children", Json::array()},
                           {"pose_wrt_parent", matrix4x4(l.T_vehicle_lidar)}};
    }
    for (const core::CameraSensor& c : info.cameras) {
        children.push_back(c.name);
        systems[c.name] = {{"type", "sensor_cs"},
                           {"parent", kVehicleFrame},
                           {"children", Json::array()},
                           {"pose_wrt_parent", matrix4x4(c.T_vehicle_camera)}};
    }
    systems[kWorldFrame] = {
        {"type", "scene_cs"}, {"parent", ""}, {"children", Json::array({kVehicleFrame})}};
    systems[kVehicleFrame] = {
        {"type", "local_cs"}, {"parent", kWorldFrame}, {"children", children}};
    return systems;
}

Json streams(const core::SequenceInfo& info) {
    Json out = Json::object();
    for (const core::LidarSensor& l : info.lidars)
        out[l.name] = {{"type", "lidar"}, {"description", "zopp LiDAR " + l.name}};
    for (const core::CameraSensor& c : info.cameras) {
        const core::Intrinsics& K = c.model.intrinsics();
        const core::Distortion& d = c.model.distortion();
        out[c.name] = {{"type", "camera"},
                       {"description", "zopp camera " + c.name + " (OpenCV axes)"},
                       {"stream_properties",
                        {{"intrinsics_pinhole",
                          {{"width_px", c.model.width_px()},
                           {"height_px", c.model.height_px()},
                           {"camera_matrix_3x4",
                            {K.fx, 0.0, K.cx, 0.0, 0.0, K.fy, K.cy, 0.0, 0.0, 0.0, 1.0, 0.0}},
                           {"distortion_coeffs_1xN", {d.k1, d.k2, d.p1, d.p2, d.k3}}}}}}};
    }
    return out;
}

Json cuboid(const ExportBox& b) {
    const double half = b.box.heading_rad / 2.0;
    return {{"name", "box3d"},
            {"coordinate_system", kVehicleFrame},
            {"val",
             {b.box.center.x(), b.box.center.y(), b.box.center.z(), 0.0, 0.0, std::sin(half),
              std::cos(half), b.box.size.x(), b.box.size.y(), b.box.size.z()}}};
}

}  // namespace

void write_openlabel(const ExportRun& run,
                     const ExportOptions&,
                     const Out& out,
                     const ExportProgress& progress) {
    Json objects = Json::object();
    Json frames = Json::object();
    std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> span;  // first, last frame
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        Json frame_objects = Json::object();
        for (const ExportBox& b : run.frames[f]) {
            span.emplace(b.track_id, std::pair{f, f}).first->second.second = f;
            objects[std::to_string(b.track_id)] = {
                {"name",
                 std::string(core::class_name(b.class_id)) + "-" + std::to_string(b.track_id)},
                {"type", std::string(core::class_name(b.class_id))}};
            frame_objects[std::to_string(b.track_id)] = {
                {"object_data",
                 {{"cuboid", Json::array({cuboid(b)})},
                  {"num", Json::array({Json{{"name", "score"}, {"val", b.score}}})},
                  {"text", Json::array({Json{
                               {"name", "motion"},
                               {"val", b.motion == core::MotionState::kDynamic ? "dynamic"
                                                                               : "static"}}})}}}};
        }
        Json transform = {{"src", kVehicleFrame},
                          {"dst", kWorldFrame},
                          {"transform_src_to_dst", matrix4x4(run.poses[f].T_world_vehicle)}};
        frames[std::to_string(f)] = {
            {"objects", frame_objects},
            {"frame_properties",
             {{"timestamp", run.poses[f].timestamp_s},
              {"transforms", {{std::string(kVehicleFrame) + "_to_" + kWorldFrame, transform}}}}}};
    }
    for (const auto& [id, first_last] : span) {
        objects[std::to_string(id)]["frame_intervals"] = Json::array(
            {Json{{"frame_start", first_last.first}, {"frame_end", first_last.second}}});
    }
    const std::size_t last = run.info.frame_count == 0 ? 0 : run.info.frame_count - 1;
    const Json document = {
        {"openlabel",
         {{"metadata",
           {{"schema_version", "1.0.0"}, {"name", run.info.name}, {"annotator", "zopp"}}},
          {"coordinate_systems", coordinate_systems(run.info)},
          {"streams", streams(run.info)},
          {"objects", objects},
          {"frames", frames},
          {"frame_intervals", Json::array({Json{{"frame_start", 0}, {"frame_end", last}}})}}}};
    write_export_json(out / "openlabel.json", document);
    if (progress) progress(1.0);
}

}  // namespace zopp::io::exports
