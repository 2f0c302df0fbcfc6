// SPDX-License-Identifier: MIT
// MCAP for Foxglove / Lichtblick: run.mcap with, per frame, /boxes (foxglove.SceneUpdate: one
// entity per box, a cube at the box centre with the yaw quaternion and size l, w, h, plus a text
// with class and track id), /lidar (foxglove.PointCloud, float32 x, y, z, intensity, at most
// mcap_max_points points, every k-th) in frame "vehicle", and /tf (foxglove.FrameTransform
// world -> vehicle). JSON message encoding, so bytes fields are base64.
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/mcap_writer.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp::io::exports {
namespace {

constexpr const char* kSceneSchema =
    R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array"}}})";
constexpr const char* kPointCloudSchema =
    R"({"title":"foxglove.PointCloud","type":"object","properties":{"timestamp":{"type":"object"},"frame_id":{"type":"string"},"pose":{"type":"object"},"point_stride":{"type":"integer"},"fields":{"type":"array"},"data":{"type":"string","contentEncoding":"base64"}}})";
constexpr const char* kTransformSchema =
    R"({"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":{"type":"object"},"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object"},"rotation":{"type":"object"}}})";

std::string base64(const std::uint8_t* data, std::size_t n) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((n + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < n; i += 3) {
        const std::uint32_t v =
            (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
        out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63],
                kAlphabet[v & 63]};
    }
    if (i < n) {
        const std::uint32_t v =
            (std::uint32_t{data[i]} << 16) | (i + 1 < n ? std::uint32_t{data[i + 1]} << 8 : 0U);
        out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63],
                i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=', '='};
    }
    return out;
}

Json stamp(std::uint64_t ns) {
    return {{"sec", ns / 1000000000ULL}, {"nsec", ns % 1000000000ULL}};
}

Json vec3(const Eigen::Vector3d& v) {
    return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}};
}

Json quat(const Eigen::Quaterniond& q) {
    return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}

Json scene_update(const std::vector<ExportBox>& boxes, std::uint64_t ns) {
    Json entities = Json::array();
    for (const ExportBox& b : boxes) {
        const Eigen::Quaterniond q(Eigen::AngleAxisd(b.box.heading_rad, Eigen::Vector3d::UnitZ()));
        const Json pose = {{"position", vec3(b.box.center)}, {"orientation", quat(q)}};
        const std::string name =
            std::string(core::class_name(b.class_id)) + " " + std::to_string(b.track_id);
        const Json color = {{"r", 0.2}, {"g", 0.8}, {"b", 1.0}, {"a", 0.4}};
        const Eigen::Vector3d top = b.box.center + Eigen::Vector3d(0, 0, b.box.size.z() / 2 + 0.3);
        entities.push_back(
            {{"timestamp", stamp(ns)},
             {"frame_id", "vehicle"},
             {"id", "track-" + std::to_string(b.track_id)},
             {"lifetime", stamp(0)},
             {"frame_locked", false},
             {"metadata",
              {{{"key", "class"}, {"value", std::string(core::class_name(b.class_id))}},
               {{"key", "score"}, {"value", format_text("%.3f", b.score)}}}},
             {"cubes",
              Json::array({Json{{"pose", pose}, {"size", vec3(b.box.size)}, {"color", color}}})},
             {"texts",
              Json::array({Json{{"pose",
                                 {{"position", vec3(top)},
                                  {"orientation", quat(Eigen::Quaterniond::Identity())}}},
                                {"billboard", true},
                                {"font_size", 14.0},
                                {"scale_invariant", true},
                                {"color", {{"r", 1.0}, {"g", 1.0}, {"b", 1.0}, {"a", 1.0}}},
                                {"text", name}}})},
             {"arrows", Json::array()},
             {"spheres", Json::array()},
             {"cylinders", Json::array()},
             {"lines", Json::array()},
             {"triangles", Json::array()},
             {"models", Json::array()}});
    }
    // Replace the previous frame's entities: delete all (type 1) at this time, then add.
    const Json delete_all = {{"timestamp", stamp(ns)}, {"type", 1}, {"id", ""}};
    return {{"deletions", Json::array({delete_all})}, {"entities", entities}};
}

// The message's JSON text. The points' base64 (most of a frame's bytes) is spliced in after the
// dump rather than dumped: its characters need no escaping, and nlohmann's dump would scan each
// one (5 % of a 200-frame `--to all`). The text is the same as dumping it.
std::string point_cloud(const core::PointCloud& cloud, std::size_t max_points, std::uint64_t ns) {
    const std::size_t n = cloud.size();
    const std::size_t stride =
        max_points == 0 || n <= max_points ? 1 : (n + max_points - 1) / max_points;
    std::vector<core::PointXYZI> kept;
    kept.reserve(n / stride + 1);
    for (std::size_t i = 0; i < n; i += stride)
        kept.push_back(cloud.points[i]);
    Json fields = Json::array();
    const char* names[4] = {"x", "y", "z", "intensity"};
    for (int i = 0; i < 4; ++i)
        fields.push_back({{"name", names[i]}, {"offset", 4 * i}, {"type", 7}});  // 7 = FLOAT32
    const Json message = {{"timestamp", stamp(ns)},
                          {"frame_id", "vehicle"},
                          {"pose",
                           {{"position", vec3(Eigen::Vector3d::Zero())},
                            {"orientation", quat(Eigen::Quaterniond::Identity())}}},
                          {"point_stride", sizeof(core::PointXYZI)},
                          {"fields", fields},
                          {"data", ""}};
    std::string text = message.dump();
    static constexpr std::string_view kData = "\"data\":\"\"";
    const std::size_t at = text.find(kData);
    text.insert(at + kData.size() - 1, base64(reinterpret_cast<const std::uint8_t*>(kept.data()),
                                              kept.size() * sizeof(core::PointXYZI)));
    return text;
}

Json frame_transform(const core::FramePose& pose, std::uint64_t ns) {
    return {{"timestamp", stamp(ns)},
            {"parent_frame_id", "world"},
            {"child_frame_id", "vehicle"},
            {"translation", vec3(pose.T_world_vehicle.translation())},
            {"rotation", quat(Eigen::Quaterniond(pose.T_world_vehicle.rotation()))}};
}

}  // namespace

void write_mcap(const ExportRun& run,
                const ExportOptions& options,
                const Out& out,
                const ExportProgress& progress) {
    const std::size_t n = run.info.frame_count;
    std::vector<std::array<std::string, 3>> messages(n);  // boxes, points, tf per frame
    std::vector<std::uint64_t> times(n);
    for_each_frame(n, progress, [&](std::size_t f) {
        times[f] =
            static_cast<std::uint64_t>(std::llround(std::max(0.0, run.poses[f].timestamp_s) * 1e9));
        messages[f] = {scene_update(run.frames[f], times[f]).dump(),
                       point_cloud(run.read_points(f), options.mcap_max_points, times[f]),
                       frame_transform(run.poses[f], times[f]).dump()};
    });
    McapWriter writer("", "zopp export");
    const std::uint16_t boxes =
        writer.add_channel(writer.add_schema("foxglove.SceneUpdate", kSceneSchema), "/boxes");
    const std::uint16_t lidar =
        writer.add_channel(writer.add_schema("foxglove.PointCloud", kPointCloudSchema), "/lidar");
    const std::uint16_t tf =
        writer.add_channel(writer.add_schema("foxglove.FrameTransform", kTransformSchema), "/tf");
    for (std::size_t f = 0; f < n; ++f) {
        writer.add_message(tf, times[f], messages[f][2]);
        writer.add_message(boxes, times[f], messages[f][0]);
        writer.add_message(lidar, times[f], messages[f][1]);
    }
    write_export_file(out / "run.mcap", writer.finish());
}

}  // namespace zopp::io::exports
