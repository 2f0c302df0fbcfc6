// SPDX-License-Identifier: MIT
#include "zopp/io/generic/generic_convert.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/csv_table.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/pointcloud/point_file.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_fields.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::generic {
namespace {

// Hand-written or few-digit calibrations are orthonormal only to their printed precision: within
// this a rotation is snapped to the nearest one, beyond it the matrix is refused.
constexpr double kRotationTolerance = 1e-3;
constexpr double kDefaultFrameRateHz = 10.0;

core::SequenceInfo read_rig(const std::filesystem::path& input) {
    const std::filesystem::path path = input / "rig.json";
    if (!std::filesystem::exists(path)) {
        throw InputError(input, "not a generic rig folder: no rig.json");
    }
    const Json document = load_json_file(path, kRigFormat);
    const JsonField root = root_field(path, document);
    core::SequenceInfo info;
    const std::optional<JsonField> name = root.optional("name");
    std::filesystem::path folder = input.lexically_normal();
    if (folder.filename().empty()) folder = folder.parent_path();
    info.name = name ? name->nonempty_string() : "generic-" + folder.filename().string();
    std::set<std::string> names;
    if (const std::optional<JsonField> lidars = root.optional("lidars")) {
        for (std::size_t i = 0; i < lidars->array_size(); ++i) {
            const JsonField lidar = lidars->at(i);
            const std::string lidar_name = lidar["name"].nonempty_string();
            check_sensor_name(lidar["name"], lidar_name, names);
            info.lidars.push_back(
                {lidar_name, lidar["T_vehicle_lidar"].transform_snapped(kRotationTolerance)});
        }
    }
    if (const std::optional<JsonField> cameras = root.optional("cameras")) {
        for (std::size_t i = 0; i < cameras->array_size(); ++i)
            info.cameras.push_back(read_camera(cameras->at(i), names, kRotationTolerance));
    }
    if (info.lidars.empty() && info.cameras.empty()) {
        root.fail("no sensors: lidars and cameras are both empty or absent");
    }
    if (const std::optional<JsonField> rate = root.optional("frame_rate_hz")) {
        info.frame_rate_hz = rate->number_at_least(0.0, /*strict=*/true);
    } else {
        info.frame_rate_hz = 0.0;  // from the timestamps, below
    }
    return info;
}

struct PoseRow {
    std::string frame;
    double timestamp_s = 0.0;
    core::SE3 T_world_vehicle;
    std::size_t row = 0;
};

// poses.csv: a header row naming the columns (any order, other columns ignored), one row per
// frame; sorted here by timestamp, which must be strictly increasing.
std::vector<PoseRow> read_pose_rows(const std::filesystem::path& path) {
    const CsvTable table(path);
    const std::size_t frame = table.column("frame");
    const std::size_t time = table.column("timestamp_s");
    const std::size_t t[3] = {table.column("x"), table.column("y"), table.column("z")};
    const std::size_t q[4] = {table.column("qw"), table.column("qx"), table.column("qy"),
                              table.column("qz")};
    std::vector<PoseRow> rows;
    std::set<std::string> seen;
    for (std::size_t r = 0; r < table.size(); ++r) {
        PoseRow row;
        row.row = r;
        row.frame = table.text(r, frame);
        if (row.frame.empty()) table.fail(r, "empty frame name");
        if (!seen.insert(row.frame).second) {
            table.fail(r, "frame \"" + row.frame + "\" is listed twice");
        }
        row.timestamp_s = table.number(r, time);
        const Eigen::Quaterniond quaternion(table.number(r, q[0]), table.number(r, q[1]),
                                            table.number(r, q[2]), table.number(r, q[3]));
        if (std::abs(quaternion.norm() - 1.0) > kRotationTolerance) {
            table.fail(r, "qw, qx, qy, qz is not a unit quaternion (norm " +
                              number_text(quaternion.norm()) + ")");
        }
        row.T_world_vehicle = core::SE3(
            quaternion.normalized().toRotationMatrix(),
            Eigen::Vector3d(table.number(r, t[0]), table.number(r, t[1]), table.number(r, t[2])));
        rows.push_back(row);
    }
    if (rows.empty()) throw InputError(path, "no pose rows");
    std::sort(rows.begin(), rows.end(),
              [](const PoseRow& a, const PoseRow& b) { return a.timestamp_s < b.timestamp_s; });
    for (std::size_t i = 1; i < rows.size(); ++i) {
        if (!(rows[i].timestamp_s > rows[i - 1].timestamp_s)) {
            table.fail(rows[i].row, "frame \"" + rows[i].frame +
                                        "\" has the timestamp of frame \"" + rows[i - 1].frame +
                                        "\"");
        }
    }
    return rows;
}

// The one file of a sensor in a frame folder, among the accepted extensions.
std::filesystem::path sensor_file(const std::filesystem::path& folder,
                                  const std::string& sensor,
                                  const std::vector<std::string>& extensions,
                                  const std::string& what) {
    std::vector<std::filesystem::path> found;
    std::string tried;
    for (const std::string& extension : extensions) {
        const std::filesystem::path candidate = folder / (sensor + extension);
        if (std::filesystem::is_regular_file(candidate)) found.push_back(candidate);
        tried += (tried.empty() ? "" : ", ") + sensor + extension;
    }
    if (found.empty()) {
        throw InputError(folder, "no " + what + " \"" + sensor + "\" (" + tried + ")");
    }
    if (found.size() > 1) {
        throw InputError(folder, "two files for " + what + " \"" + sensor +
                                     "\": " + found[0].filename().string() + " and " +
                                     found[1].filename().string());
    }
    return found[0];
}

// The frame's point files, moved into the vehicle frame (zopp's LiDAR files are in it) and
// written; the clouds are returned for the truth labels.
std::vector<core::PointCloud> convert_lidars(const std::filesystem::path& folder,
                                             std::size_t f,
                                             const core::SequenceInfo& info,
                                             const std::filesystem::path& out,
                                             GenericConvertStats& stats) {
    std::vector<core::PointCloud> clouds;
    for (const core::LidarSensor& lidar : info.lidars) {
        const std::filesystem::path file =
            sensor_file(folder, lidar.name, {".ply", ".pcd", ".bin"}, "point file for LiDAR");
        pointcloud::PointFile points = pointcloud::read_point_file(file);
        if (points.non_finite_dropped > 0) {
            if (stats.files_with_non_finite == 0) stats.first_non_finite = file;
            ++stats.files_with_non_finite;
            stats.non_finite_dropped += points.non_finite_dropped;
        }
        for (core::PointXYZI& p : points.cloud.points) {
            const Eigen::Vector3d v = lidar.T_vehicle_lidar * Eigen::Vector3f(p.x, p.y, p.z);
            p.x = static_cast<float>(v.x());
            p.y = static_cast<float>(v.y());
            p.z = static_cast<float>(v.z());
        }
        write_lidar_file(lidar_file(out, f, lidar.name), points.cloud);
        clouds.push_back(std::move(points.cloud));
    }
    return clouds;
}

// The frame's images, checked against rig.json's sizes and copied unchanged (no re-encoding; a
// sequence names JPEGs .jpg).
void copy_images(const std::filesystem::path& folder,
                 std::size_t f,
                 const core::SequenceInfo& info,
                 const std::filesystem::path& out) {
    for (const core::CameraSensor& camera : info.cameras) {
        const std::filesystem::path image =
            sensor_file(folder, camera.name, {".jpg", ".jpeg", ".png"}, "image for camera");
        const ImageSize size = read_image_size(image);
        if (size.width_px != camera.model.width_px() ||
            size.height_px != camera.model.height_px()) {
            throw InputError(image, "is " + std::to_string(size.width_px) + "x" +
                                        std::to_string(size.height_px) + ", rig.json says " +
                                        std::to_string(camera.model.width_px()) + "x" +
                                        std::to_string(camera.model.height_px()));
        }
        const std::string extension = image.extension() == ".png" ? ".png" : ".jpg";
        write_file_atomic(frame_folder(out, f) / (camera.name + extension), read_file_bytes(image));
    }
}

}  // namespace

GenericConvertStats convert_generic(const std::filesystem::path& input,
                                    const std::filesystem::path& out,
                                    const ConvertProgress& progress) {
    core::SequenceInfo info = read_rig(input);
    const std::filesystem::path poses_path = input / "poses.csv";
    const std::vector<PoseRow> rows = read_pose_rows(poses_path);
    const std::filesystem::path frames = input / "frames";
    if (!std::filesystem::is_directory(frames)) throw InputError(input, "no frames/ folder");
    std::set<std::string> folders;
    for (const auto& entry : std::filesystem::directory_iterator(frames)) {
        if (entry.is_directory()) folders.insert(entry.path().filename().string());
    }
    for (const PoseRow& row : rows) {
        if (folders.erase(row.frame) == 0) {
            throw InputError(poses_path, "row " + std::to_string(row.row + 2) + ": frame \"" +
                                             row.frame + "\" has no folder frames/" + row.frame +
                                             "/");
        }
    }
    if (!folders.empty()) {
        throw InputError(frames / *folders.begin(), "frame has no row in poses.csv");
    }
    info.frame_count = rows.size();
    if (info.frame_rate_hz == 0.0) {
        // Not given: the mean rate of the log.
        info.frame_rate_hz = rows.size() > 1
                                 ? static_cast<double>(rows.size() - 1) /
                                       (rows.back().timestamp_s - rows.front().timestamp_s)
                                 : kDefaultFrameRateHz;
    }

    // Optional truth boxes (boxes.json, zopp-boxes/1, frames numbered as above): copied to
    // gt/boxes.json, and gt/points/ derived from them (the points inside each box).
    const std::filesystem::path boxes_path = input / "boxes.json";
    const bool has_boxes = std::filesystem::exists(boxes_path);
    std::vector<core::Track> tracks;
    if (has_boxes) tracks = read_boxes(boxes_path, rows.size());
    if (has_boxes && info.lidars.empty()) {
        throw InputError(boxes_path, "truth boxes need a LiDAR: rig.json has none");
    }

    GenericConvertStats stats;
    std::vector<core::FramePose> poses;
    for (std::size_t f = 0; f < rows.size(); ++f) {
        const std::filesystem::path folder = frames / rows[f].frame;
        const std::vector<core::PointCloud> clouds = convert_lidars(folder, f, info, out, stats);
        copy_images(folder, f, info, out);
        if (has_boxes) {
            const std::vector<LabelBox> boxes = label_boxes_of_frame(tracks, f);
            std::vector<core::PointLabel> labels;
            for (const core::PointCloud& cloud : clouds)
                append_labels_from_boxes(cloud, boxes, labels);
            write_point_labels(out / "gt" / "points" / (frame_stem(f) + ".bin"), labels);
            count_points_in_boxes(clouds, f, tracks);
        }
        poses.push_back({f, rows[f].timestamp_s, rows[f].T_world_vehicle});
        report(progress, static_cast<double>(f + 1) / static_cast<double>(rows.size()));
    }
    if (has_boxes) {
        write_boxes(out / "gt" / "boxes.json", tracks);
        write_sequence_info(out, info, kPointLabelsFromBoxes);
    } else {
        write_sequence_info(out, info);
    }
    write_poses(out, poses);
    return stats;
}

}  // namespace zopp::io::generic
