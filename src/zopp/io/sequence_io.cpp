// SPDX-License-Identifier: MIT
#include "zopp/io/sequence_io.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/sequence_fields.hpp"

namespace zopp::io {
namespace {

constexpr std::uint64_t kMaxImageSide = 16384;
constexpr std::uint64_t kMaxFrames = 10'000'000;

}  // namespace

// Sensor names become file names, so they are restricted to a portable alphabet.
void check_sensor_name(const JsonField& field,
                       const std::string& name,
                       std::set<std::string>& seen) {
    for (const char c : name) {
        const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '-';
        if (!ok) field.fail("\"" + name + "\" may use only letters, digits, '_' and '-'");
    }
    if (!seen.insert(name).second) field.fail("\"" + name + "\" is used twice");
}

namespace {

core::Distortion read_distortion(const JsonField& field) {
    core::Distortion distortion;
    const std::string model = field["model"].string();
    if (model == "none") return distortion;
    if (model != "radtan") {
        field["model"].fail("expected \"none\" or \"radtan\", got \"" + model + "\"");
    }
    const std::vector<double> c = field["coefficients"].numbers(5);
    distortion.model = core::DistortionModel::kRadialTangential;
    distortion.k1 = c[0];
    distortion.k2 = c[1];
    distortion.p1 = c[2];
    distortion.p2 = c[3];
    distortion.k3 = c[4];
    return distortion;
}

Json distortion_to_json(const core::Distortion& d) {
    if (d.model == core::DistortionModel::kNone) {
        return {{"model", "none"}, {"coefficients", Json::array()}};
    }
    return {{"model", "radtan"}, {"coefficients", {d.k1, d.k2, d.p1, d.p2, d.k3}}};
}

// gt_point_labels is optional (older sequences and the synthetic drive do not say); present, it
// is one of the two documented values.
std::string check_gt_point_labels(const JsonField& root) {
    const std::optional<JsonField> field = root.optional("gt_point_labels");
    if (!field) return {};
    std::string value = field->string();
    if (value != kPointLabelsAnnotated && value != kPointLabelsFromBoxes) {
        field->fail("must be \"annotated\" or \"from_boxes\", got \"" + value + "\"");
    }
    return value;
}

}  // namespace

core::CameraSensor read_camera(const JsonField& field,
                               std::set<std::string>& names,
                               double rotation_tolerance) {
    const std::string name = field["name"].nonempty_string();
    check_sensor_name(field["name"], name, names);
    const auto width = static_cast<int>(field["width"].unsigned_integer(kMaxImageSide));
    const auto height = static_cast<int>(field["height"].unsigned_integer(kMaxImageSide));
    if (width == 0) field["width"].fail("must be positive");
    if (height == 0) field["height"].fail("must be positive");
    const std::vector<double> k = field["K"].numbers(4);
    if (!(k[0] > 0.0 && k[1] > 0.0)) field["K"].fail("focal lengths fx, fy must be positive");
    if (k[2] < 0.0 || k[2] > width || k[3] < 0.0 || k[3] > height) {
        field["K"].fail("principal point (" + number_text(k[2]) + ", " + number_text(k[3]) +
                        ") lies outside the " + std::to_string(width) + "x" +
                        std::to_string(height) + " image: inconsistent calibration");
    }
    const core::Intrinsics intrinsics{k[0], k[1], k[2], k[3]};
    return {
        name, core::PinholeCamera(width, height, intrinsics, read_distortion(field["distortion"])),
        rotation_tolerance > 0.0 ? field["T_vehicle_camera"].transform_snapped(rotation_tolerance)
                                 : field["T_vehicle_camera"].transform()};
}

std::string frame_stem(std::size_t frame) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%06zu", frame);
    return buffer;
}

std::filesystem::path frame_folder(const std::filesystem::path& sequence, std::size_t frame) {
    return sequence / "frames" / frame_stem(frame);
}

std::filesystem::path lidar_file(const std::filesystem::path& sequence,
                                 std::size_t frame,
                                 std::string_view lidar) {
    return frame_folder(sequence, frame) / ("lidar_" + std::string(lidar) + ".bin");
}

std::filesystem::path camera_file(const std::filesystem::path& sequence,
                                  std::size_t frame,
                                  std::string_view camera) {
    const std::filesystem::path folder = frame_folder(sequence, frame);
    const std::filesystem::path jpg = folder / (std::string(camera) + ".jpg");
    if (std::filesystem::exists(jpg)) return jpg;
    return folder / (std::string(camera) + ".png");
}

namespace {

// A LiDAR's optional beam table: elevations in degrees, ascending, each within (-90, 90).
// Absent (sequences written before it existed, sensors of unknown model): empty.
std::vector<double> read_beam_elevations(const JsonField& lidar) {
    const std::optional<JsonField> table = lidar.optional("beam_elevations_deg");
    std::vector<double> e;
    if (!table) return e;
    const std::size_t n = table->array_size();
    if (n == 0) table->fail("must list at least one beam (leave the field out when unknown)");
    for (std::size_t i = 0; i < n; ++i) {
        const JsonField v = table->at(i);
        const double deg = v.number();
        if (!(std::abs(deg) < 90.0)) v.fail("must lie strictly between -90 and 90 degrees");
        if (!e.empty() && !(deg > e.back()))
            v.fail("not above the previous beam's " + number_text(e.back()) +
                   " (beams ascending, each once)");
        e.push_back(deg);
    }
    return e;
}

}  // namespace

core::SequenceInfo read_sequence_info(const std::filesystem::path& sequence) {
    const std::filesystem::path path = sequence / "sequence.json";
    if (!std::filesystem::is_directory(sequence)) {
        throw InputError(sequence, "not a folder (expected a zopp-sequence/1 folder)");
    }
    const Json document = load_json_file(path, kSequenceFormat);
    const JsonField root = root_field(path, document);
    core::SequenceInfo info;
    info.name = root["name"].string();
    info.frame_count = root["frame_count"].unsigned_integer(kMaxFrames);
    if (info.frame_count == 0) root["frame_count"].fail("must be at least 1");
    info.frame_rate_hz = root["frame_rate_hz"].number_at_least(0.0, /*strict=*/true);
    std::set<std::string> names;
    const JsonField lidars = root["lidars"];
    for (std::size_t i = 0; i < lidars.array_size(); ++i) {
        const JsonField lidar = lidars.at(i);
        const std::string name = lidar["name"].nonempty_string();
        check_sensor_name(lidar["name"], name, names);
        info.lidars.push_back(
            {name, lidar["T_vehicle_lidar"].transform(), read_beam_elevations(lidar)});
    }
    const JsonField cameras = root["cameras"];
    for (std::size_t i = 0; i < cameras.array_size(); ++i) {
        info.cameras.push_back(read_camera(cameras.at(i), names));
    }
    if (info.lidars.empty() && info.cameras.empty()) {
        root.fail("no sensors: lidars and cameras are both empty");
    }
    check_gt_point_labels(root);
    return info;
}

std::string read_gt_point_labels(const std::filesystem::path& sequence) {
    const std::filesystem::path path = sequence / "sequence.json";
    const Json document = load_json_file(path, kSequenceFormat);
    return check_gt_point_labels(root_field(path, document));
}

std::vector<core::FramePose> read_poses(const std::filesystem::path& sequence,
                                        const core::SequenceInfo& info) {
    const std::filesystem::path path = sequence / "poses.json";
    const Json document = load_json_file(path, kPosesFormat);
    const JsonField frames = root_field(path, document)["frames"];
    if (frames.array_size() != info.frame_count) {
        frames.fail("has " + std::to_string(frames.array_size()) + " poses, sequence.json says " +
                    std::to_string(info.frame_count) + " frames");
    }
    std::vector<core::FramePose> poses;
    poses.reserve(info.frame_count);
    for (std::size_t i = 0; i < frames.array_size(); ++i) {
        const JsonField frame = frames.at(i);
        core::FramePose pose;
        pose.index = frame["index"].unsigned_integer();
        if (pose.index != i) {
            frame["index"].fail("expected " + std::to_string(i) + " (frames in order), got " +
                                std::to_string(pose.index));
        }
        pose.timestamp_s = frame["timestamp"].number();
        if (i > 0 && !(pose.timestamp_s > poses.back().timestamp_s)) {
            frame["timestamp"].fail("not after the previous frame's (" +
                                    number_text(poses.back().timestamp_s) + ")");
        }
        pose.T_world_vehicle = frame["T_world_vehicle"].transform();
        poses.push_back(pose);
    }
    return poses;
}

namespace {

Json sequence_json(const core::SequenceInfo& info) {
    Json lidars = Json::array();
    for (const core::LidarSensor& lidar : info.lidars) {
        Json l = {{"name", lidar.name},
                  {"T_vehicle_lidar", matrix_to_json(lidar.T_vehicle_lidar.matrix())}};
        if (!lidar.beam_elevations_deg.empty())
            l["beam_elevations_deg"] = lidar.beam_elevations_deg;
        lidars.push_back(std::move(l));
    }
    Json cameras = Json::array();
    for (const core::CameraSensor& camera : info.cameras) {
        const core::Intrinsics& k = camera.model.intrinsics();
        cameras.push_back({{"name", camera.name},
                           {"width", camera.model.width_px()},
                           {"height", camera.model.height_px()},
                           {"K", {k.fx, k.fy, k.cx, k.cy}},
                           {"distortion", distortion_to_json(camera.model.distortion())},
                           {"T_vehicle_camera", matrix_to_json(camera.T_vehicle_camera.matrix())}});
    }
    return {{"format", kSequenceFormat},
            {"name", info.name},
            {"frame_count", info.frame_count},
            {"frame_rate_hz", info.frame_rate_hz},
            {"lidars", lidars},
            {"cameras", cameras}};
}

}  // namespace

void write_sequence_info(const std::filesystem::path& sequence, const core::SequenceInfo& info) {
    write_json_atomic(sequence / "sequence.json", sequence_json(info));
}

void write_sequence_info(const std::filesystem::path& sequence,
                         const core::SequenceInfo& info,
                         std::string_view gt_point_labels) {
    if (gt_point_labels != kPointLabelsAnnotated && gt_point_labels != kPointLabelsFromBoxes) {
        throw std::invalid_argument("gt_point_labels must be annotated or from_boxes");
    }
    Json document = sequence_json(info);
    document["gt_point_labels"] = gt_point_labels;
    write_json_atomic(sequence / "sequence.json", document);
}

void write_poses(const std::filesystem::path& sequence, const std::vector<core::FramePose>& poses) {
    Json frames = Json::array();
    for (const core::FramePose& pose : poses) {
        frames.push_back({{"index", pose.index},
                          {"timestamp", pose.timestamp_s},
                          {"T_world_vehicle", matrix_to_json(pose.T_world_vehicle.matrix())}});
    }
    write_json_atomic(sequence / "poses.json", {{"format", kPosesFormat}, {"frames", frames}});
}

void write_frame(const std::filesystem::path& sequence,
                 const core::SequenceInfo& info,
                 const core::Frame& frame) {
    if (frame.lidar.size() != info.lidars.size() || frame.images.size() != info.cameras.size()) {
        throw std::invalid_argument("write_frame: frame does not match the sequence's sensors");
    }
    const std::size_t index = frame.pose.index;
    for (std::size_t i = 0; i < info.lidars.size(); ++i) {
        write_lidar_file(lidar_file(sequence, index, info.lidars[i].name), frame.lidar[i]);
    }
    for (std::size_t i = 0; i < info.cameras.size(); ++i) {
        write_image8(frame_folder(sequence, index) / (info.cameras[i].name + ".png"),
                     frame.images[i]);
    }
}

void check_image_size(const std::filesystem::path& path,
                      const core::CameraSensor& sensor,
                      int width_px,
                      int height_px) {
    if (width_px != sensor.model.width_px() || height_px != sensor.model.height_px()) {
        throw InputError(path, "image is " + std::to_string(width_px) + "x" +
                                   std::to_string(height_px) + ", sequence.json says " +
                                   sensor.name + " is " + std::to_string(sensor.model.width_px()) +
                                   "x" + std::to_string(sensor.model.height_px()));
    }
}

SequenceReader::SequenceReader(std::filesystem::path sequence)
    : path_(std::move(sequence)),
      info_(read_sequence_info(path_)),
      poses_(read_poses(path_, info_)) {}

core::PointCloud SequenceReader::read_lidar(std::size_t frame, std::size_t lidar) const {
    return read_lidar_file(lidar_file(path_, frame, info_.lidars.at(lidar).name));
}

std::vector<core::PointXYZI> SequenceReader::read_points(std::size_t frame) const {
    std::vector<core::PointXYZI> points;
    for (std::size_t l = 0; l < info_.lidars.size(); ++l) {
        const core::PointCloud cloud = read_lidar(frame, l);
        points.insert(points.end(), cloud.points.begin(), cloud.points.end());
    }
    return points;
}

core::Image8 SequenceReader::read_image(std::size_t frame, std::size_t camera) const {
    core::Image8 image;
    read_image(frame, camera, image);
    return image;
}

void SequenceReader::read_image(std::size_t frame, std::size_t camera, core::Image8& image) const {
    const core::CameraSensor& sensor = info_.cameras.at(camera);
    const std::filesystem::path path = camera_file(path_, frame, sensor.name);
    read_image8(path, image);
    check_image_size(path, sensor, image.width_px, image.height_px);
}

core::Frame SequenceReader::read_frame(std::size_t frame) const {
    if (frame >= info_.frame_count) {
        throw std::out_of_range("frame " + std::to_string(frame) + " of a " +
                                std::to_string(info_.frame_count) + "-frame sequence");
    }
    core::Frame out;
    out.pose = poses_[frame];
    for (std::size_t i = 0; i < info_.lidars.size(); ++i)
        out.lidar.push_back(read_lidar(frame, i));
    for (std::size_t i = 0; i < info_.cameras.size(); ++i)
        out.images.push_back(read_image(frame, i));
    return out;
}

}  // namespace zopp::io
