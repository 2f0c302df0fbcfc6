// SPDX-License-Identifier: MIT
// Labelling-tool pre-labels, each keeping zopp's track ids:
// - Xtreme1: result/NNNNNN.json per frame, 3D_BOX objects (contour center3D, size3D = l, w, h,
//   rotation3D z = yaw) in the vehicle frame, trackId/trackName from the track id;
// - Segments.ai: a point cloud cuboid sequence: label.json (the label attributes: per frame
//   cuboids with track_id, world frame), sample.json (per frame ego_pose) and categories.
#include <cmath>
#include <map>
#include <string>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::exports {
namespace {

Json xyz(const Eigen::Vector3d& v) {
    return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}};
}

Json xtreme1_object(const ExportBox& b) {
    return {{"id", "zopp-" + std::to_string(b.frame) + "-" + std::to_string(b.track_id)},
            {"type", "3D_BOX"},
            {"className", std::string(core::class_name(b.class_id))},
            {"trackId", "zopp-" + std::to_string(b.track_id)},
            {"trackName", std::to_string(b.track_id)},
            {"classValues", Json::array()},
            {"contour",
             {{"pointN", b.num_points},
              {"points", Json::array()},
              {"size3D", xyz(b.box.size)},
              {"center3D", xyz(b.box.center)},
              {"viewIndex", 0},
              {"rotation3D", {{"x", 0.0}, {"y", 0.0}, {"z", b.box.heading_rad}}}}},
            {"modelConfidence", b.score},
            {"modelClass", std::string(core::class_name(b.class_id))}};
}

// Category ids for Segments.ai: 1.. in taxonomy order of the thing classes.
int segments_category(core::ClassId id) {
    return static_cast<int>(id);
}

}  // namespace

void write_xtreme1(const ExportRun& run,
                   const ExportOptions&,
                   const Out& out,
                   const ExportProgress& progress) {
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        Json objects = Json::array();
        for (const ExportBox& b : run.frames[f])
            objects.push_back(xtreme1_object(b));
        write_export_json(out / "result" / (frame_stem(f) + ".json"), {{"version", "Xtreme1 V0.6"},
                                                                       {"sourceName", "zopp"},
                                                                       {"sourceType", "MODEL"},
                                                                       {"objects", objects}});
    });
}

void write_segments(const ExportRun& run,
                    const ExportOptions&,
                    const Out& out,
                    const ExportProgress& progress) {
    Json label_frames = Json::array();
    Json sample_frames = Json::array();
    std::map<core::ClassId, bool> used;
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        Json annotations = Json::array();
        for (const ExportBox& b : run.frames[f]) {
            const WorldBox w = to_world(b, run.poses[f]);
            used[b.class_id] = true;
            annotations.push_back({{"id", b.track_id},
                                   {"category_id", segments_category(b.class_id)},
                                   {"type", "cuboid"},
                                   {"position", xyz(w.center)},
                                   {"dimensions", xyz(b.box.size)},
                                   {"yaw", w.yaw_rad},
                                   {"rotation",
                                    {{"qx", 0.0},
                                     {"qy", 0.0},
                                     {"qz", std::sin(w.yaw_rad / 2.0)},
                                     {"qw", std::cos(w.yaw_rad / 2.0)}}},
                                   {"track_id", b.track_id},
                                   {"is_keyframe", true}});
        }
        const std::string ns = std::to_string(std::llround(run.poses[f].timestamp_s * 1e9));
        label_frames.push_back(
            {{"format_version", "0.2"}, {"timestamp", ns}, {"annotations", annotations}});
        const Eigen::Quaterniond q(run.poses[f].T_world_vehicle.rotation());
        sample_frames.push_back(
            {{"name", frame_stem(f)},
             {"timestamp", ns},
             {"pcd", {{"url", "pointcloud/" + frame_stem(f) + ".pcd"}, {"type", "pcd"}}},
             {"ego_pose",
              {{"position", xyz(run.poses[f].T_world_vehicle.translation())},
               {"heading", {{"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}, {"qw", q.w()}}}}},
             {"default_z", 0.0}});
    }
    Json categories = Json::array();
    for (const auto& entry : used) {
        categories.push_back({{"id", segments_category(entry.first)},
                              {"name", std::string(core::class_name(entry.first))}});
    }
    write_export_json(out / "label.json", {{"format_version", "0.2"}, {"frames", label_frames}});
    write_export_json(out / "sample.json", {{"frames", sample_frames}});
    write_export_json(out / "task_attributes.json",
                      {{"format_version", "0.1"}, {"categories", categories}});
    if (progress) progress(1.0);
}

}  // namespace zopp::io::exports
