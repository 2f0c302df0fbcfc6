// SPDX-License-Identifier: MIT
// The KITTI tracking layout (training/ or testing/ of the tracking benchmark):
//   calib/<seq>.txt            P0..P3, R_rect, Tr_velo_cam, Tr_imu_velo ("KEY v1 v2 ...")
//   velodyne/<seq>/<frame>.bin float32 x, y, z, reflectance
//   image_02/<seq>/<frame>.png rectified left colour camera
//   label_02/<seq>.txt         frame track_id <the 15 object fields> [score]
//   oxts/<seq>.txt             one GPS/IMU line per frame: lat lon alt roll pitch yaw ...
// One calibration per sequence, so each <seq> becomes one multi-frame sequence.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/kitti/kitti_convert.hpp"
#include "zopp/io/kitti/kitti_format.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::kitti {
namespace {

constexpr const char* kLidarName = "velodyne";
constexpr const char* kCameraName = "image_02";
constexpr double kFrameRateHz = 10.0;        // the tracking benchmark's recording rate
constexpr double kDynamicSpeedMps = 0.5;     // as the other readers
constexpr double kEarthRadiusM = 6378137.0;  // the devkit's Mercator radius

bool has_subfolder(const std::filesystem::path& folder) {
    if (!std::filesystem::is_directory(folder)) return false;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        if (entry.is_directory()) return true;
    }
    return false;
}

// A frame number from a file stem or a label field: digits only.
std::optional<std::size_t> frame_number(const std::string& text) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
        return std::nullopt;
    }
    return static_cast<std::size_t>(std::strtoull(text.c_str(), nullptr, 10));
}

// oxts/<seq>.txt: line i is frame i; its first six values are latitude and longitude (degrees),
// altitude (m), roll, pitch and yaw (rad). The devkit turns them into an IMU pose by a Mercator
// projection whose scale is fixed by the first line's latitude, and R = Rz(yaw) Ry(pitch) Rx(roll).
std::vector<core::SE3> read_oxts_poses(const std::filesystem::path& path) {
    std::vector<std::array<double, 6>> rows;
    std::istringstream text(read_file_text(path));
    std::string line;
    std::size_t number = 0;
    std::size_t blank_lines = 0;
    while (std::getline(text, line)) {
        ++number;
        std::istringstream fields(line);
        std::array<double, 6> row{};
        std::string token;
        std::size_t n = 0;
        while (n < row.size() && fields >> token) {
            char* end = nullptr;
            row[n] = std::strtod(token.c_str(), &end);
            if (end != token.c_str() + token.size() || !std::isfinite(row[n])) {
                throw InputError(
                    path, "line " + std::to_string(number) + ": \"" + token + "\" is not a number");
            }
            ++n;
        }
        if (n == 0) {
            ++blank_lines;  // allowed at the end only: line i is frame i
            continue;
        }
        if (blank_lines > 0) {
            throw InputError(path, "line " + std::to_string(number - 1) + ": blank line");
        }
        if (n < row.size()) {
            throw InputError(path, "line " + std::to_string(number) +
                                       ": expected lat lon alt roll pitch yaw (at least 6 "
                                       "numbers), got " +
                                       std::to_string(n));
        }
        rows.push_back(row);
    }
    if (rows.empty()) throw InputError(path, "no oxts lines");
    const double scale = std::cos(rows[0][0] * std::numbers::pi / 180.0);
    std::vector<core::SE3> poses;
    for (const auto& [lat, lon, alt, roll, pitch, yaw] : rows) {
        const Eigen::Vector3d t(
            scale * kEarthRadiusM * lon * std::numbers::pi / 180.0,
            scale * kEarthRadiusM * std::log(std::tan((90.0 + lat) * std::numbers::pi / 360.0)),
            alt);
        const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
        poses.emplace_back(R, t);
    }
    return poses;
}

// One label line of a converted frame: which KITTI track, and the box (vehicle frame).
struct FrameLabel {
    std::size_t frame = 0;  // zopp frame index
    long kitti_track = 0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    core::TrackBox box;
    std::uint32_t track_id = 0;  // zopp's: 1, 2, ... by first appearance
};

// label_02/<seq>.txt: "frame track_id" then the object layout's 15 fields (and a score in
// results files, ignored). DontCare regions (track_id -1) and Misc are skipped, as are frames that
// were not converted.
std::vector<FrameLabel> read_tracking_labels(const std::filesystem::path& path,
                                             const std::map<std::size_t, std::size_t>& frame_of,
                                             const core::SE3& T_vehicle_rect) {
    std::vector<FrameLabel> labels;
    std::istringstream text(read_file_text(path));
    std::string line;
    std::size_t number = 0;
    while (std::getline(text, line)) {
        ++number;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream fields(line);
        std::string frame_text;
        long track = 0;
        fields >> frame_text;
        const std::optional<std::size_t> kitti_frame = frame_number(frame_text);
        if (!kitti_frame || !(fields >> track)) {
            throw InputError(path, "line " + std::to_string(number) +
                                       ": expected a frame number and a track id");
        }
        const ObjectLabel object = read_object_fields(fields, path, number, T_vehicle_rect);
        if (track < 0 || !object.class_id) continue;  // DontCare, Misc
        const auto frame = frame_of.find(*kitti_frame);
        if (frame == frame_of.end()) continue;  // no Velodyne scan for that frame
        labels.push_back({frame->second, track, *object.class_id, object.box});
    }
    // By frame, keeping the file's order within a frame, so that ids follow first appearance.
    std::stable_sort(labels.begin(), labels.end(),
                     [](const FrameLabel& a, const FrameLabel& b) { return a.frame < b.frame; });
    std::map<long, std::uint32_t> id_of;
    for (FrameLabel& label : labels) {
        label.track_id =
            id_of.emplace(label.kitti_track, static_cast<std::uint32_t>(id_of.size() + 1))
                .first->second;
    }
    return labels;
}

// The tracks of the labels (by frame, ids assigned): KITTI track ids -> 1, 2, ... by first
// appearance; motion from the box centre's displacement in the world frame, as the other readers.
std::vector<core::Track> tracks_of(const std::vector<FrameLabel>& labels,
                                   const std::vector<core::FramePose>& poses,
                                   const std::vector<std::size_t>& kitti_frames,
                                   const std::filesystem::path& label_path) {
    std::vector<core::Track> tracks;
    std::map<long, std::size_t> track_of;
    std::vector<Eigen::Vector3d> first_world;
    std::vector<double> first_time;
    std::vector<double> max_speed;
    for (const FrameLabel& label : labels) {
        auto [it, inserted] = track_of.emplace(label.kitti_track, tracks.size());
        const Eigen::Vector3d world = poses[label.frame].T_world_vehicle * label.box.box.center;
        const double time = poses[label.frame].timestamp_s;
        if (inserted) {
            core::Track track;
            track.id = label.track_id;
            track.class_id = label.class_id;
            tracks.push_back(track);
            first_world.push_back(world);
            first_time.push_back(time);
            max_speed.push_back(0.0);
        }
        core::Track& track = tracks[it->second];
        if (!track.boxes.empty() && track.boxes.back().frame == label.frame) {
            throw InputError(label_path, "track " + std::to_string(label.kitti_track) +
                                             " has two boxes in frame " +
                                             std::to_string(kitti_frames[label.frame]));
        }
        track.boxes.push_back(label.box);
        const double dt = time - first_time[it->second];
        if (dt > 0.0) {
            max_speed[it->second] = std::max(
                max_speed[it->second], (world - first_world[it->second]).head<2>().norm() / dt);
        }
    }
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        tracks[i].motion = max_speed[i] > kDynamicSpeedMps ? core::MotionState::kDynamic
                                                           : core::MotionState::kStatic;
    }
    return tracks;
}

// Frames: the Velodyne scans, in frame order (a frame without a scan is left out; the
// timestamps keep the gap).
struct Scans {
    std::vector<std::size_t> kitti_frames;
    std::vector<std::string> stems;  // the file names' own spelling ("000042")
    std::map<std::size_t, std::size_t> frame_of;
};

Scans list_scans(const std::filesystem::path& scans) {
    Scans out;
    std::vector<std::size_t>& kitti_frames = out.kitti_frames;
    for (const auto& entry : std::filesystem::directory_iterator(scans)) {
        if (entry.path().extension() != ".bin") continue;
        const std::optional<std::size_t> frame = frame_number(entry.path().stem().string());
        if (!frame) throw InputError(entry.path(), "scan file name is not a frame number");
        kitti_frames.push_back(*frame);
    }
    if (kitti_frames.empty()) throw InputError(scans, "no <frame>.bin scans");
    std::sort(kitti_frames.begin(), kitti_frames.end());
    for (const std::size_t f : kitti_frames) {
        out.frame_of[f] = out.stems.size();
        char stem[32];
        std::snprintf(stem, sizeof(stem), "%06zu", f);
        out.stems.emplace_back(stem);
    }
    return out;
}

// Poses: the oxts IMU pose, through the IMU -> Velodyne -> vehicle calibration, with the first
// converted frame's vehicle pose as the world origin (so poses start at the identity).
std::vector<core::FramePose> sequence_poses(const std::filesystem::path& oxts_path,
                                            const std::vector<std::size_t>& kitti_frames,
                                            const core::SE3& T_imu_velo,
                                            const core::SE3& T_vehicle_velodyne) {
    const std::vector<core::SE3> imu_poses = read_oxts_poses(oxts_path);
    if (kitti_frames.back() >= imu_poses.size()) {
        throw InputError(oxts_path, std::to_string(imu_poses.size()) + " lines, but frame " +
                                        std::to_string(kitti_frames.back()) + " has a scan");
    }
    const core::SE3 T_imu_vehicle = T_imu_velo * T_vehicle_velodyne.inverse();
    const core::SE3 T_origin_inv = (imu_poses[kitti_frames.front()] * T_imu_vehicle).inverse();
    std::vector<core::FramePose> poses;
    for (std::size_t i = 0; i < kitti_frames.size(); ++i) {
        poses.push_back({i, static_cast<double>(kitti_frames[i]) / kFrameRateHz,
                         T_origin_inv * imu_poses[kitti_frames[i]] * T_imu_vehicle});
    }
    return poses;
}

// The camera image of frame f, copied byte for byte; its size must be the first image's.
void write_image(const std::filesystem::path& image,
                 const std::filesystem::path& out,
                 std::size_t f,
                 const core::CameraSensor& camera) {
    const ImageSize size = read_image_size(image);
    if (size.width_px != camera.model.width_px() || size.height_px != camera.model.height_px()) {
        throw InputError(image, "is " + std::to_string(size.width_px) + "x" +
                                    std::to_string(size.height_px) + ", the first image " +
                                    std::to_string(camera.model.width_px()) + "x" +
                                    std::to_string(camera.model.height_px()));
    }
    write_file_atomic(frame_folder(out, f) / (std::string(kCameraName) + ".png"),
                      read_file_bytes(image));
}

// Frame f's labels (from next_label on, labels being by frame): their frame, point counts, and
// the frame's boxes for the point labels.
std::vector<LabelBox> label_frame(std::size_t f,
                                  const core::PointCloud& cloud,
                                  std::vector<FrameLabel>& labels,
                                  std::size_t& next_label) {
    std::vector<LabelBox> frame_boxes;
    for (; next_label < labels.size() && labels[next_label].frame == f; ++next_label) {
        FrameLabel& label = labels[next_label];
        label.box.frame = f;
        label.box.num_points = count_points_in(label.box.box, cloud);
        frame_boxes.push_back({label.box.box, label.class_id, label.track_id});
    }
    return frame_boxes;
}

void convert_sequence(const std::filesystem::path& input,
                      const std::string& seq,
                      const std::filesystem::path& out,
                      const std::function<void()>& frame_done) {
    const CalibFile calib(input / "calib" / (seq + ".txt"));
    const CameraCalibration camera = read_camera_calibration(calib, "R_rect", "Tr_velo_cam");
    const core::SE3 T_imu_velo = calib.rigid("Tr_imu_velo").inverse();
    const core::SE3 T_vehicle_velodyne = T_vehicle_velo();
    const std::filesystem::path scans = input / "velodyne" / seq;
    const Scans scan = list_scans(scans);
    const std::vector<std::size_t>& kitti_frames = scan.kitti_frames;
    const std::vector<std::string>& stems = scan.stems;
    const std::vector<core::FramePose> poses = sequence_poses(
        input / "oxts" / (seq + ".txt"), kitti_frames, T_imu_velo, T_vehicle_velodyne);

    core::SequenceInfo info;
    info.name = "kitti-tracking-" + seq;
    info.frame_count = kitti_frames.size();
    info.frame_rate_hz = kFrameRateHz;
    info.lidars.push_back({kLidarName, T_vehicle_velodyne});
    const std::filesystem::path images = input / "image_02" / seq;
    const bool has_images = std::filesystem::is_directory(images);
    if (has_images) {
        // The camera's size from the first image; every other image must match it.
        const ImageSize size = read_image_size(images / (stems[0] + ".png"));
        info.cameras.push_back({kCameraName,
                                core::PinholeCamera(size.width_px, size.height_px, camera.K2),
                                T_vehicle_velodyne * camera.T_cam2_velo().inverse()});
    }

    std::vector<FrameLabel> labels;
    const std::filesystem::path label_path = input / "label_02" / (seq + ".txt");
    const bool has_labels = std::filesystem::exists(label_path);
    if (has_labels) {
        labels = read_tracking_labels(label_path, scan.frame_of,
                                      T_vehicle_velodyne * camera.T_rect_velo.inverse());
    }

    std::size_t next_label = 0;
    for (std::size_t f = 0; f < kitti_frames.size(); ++f) {
        const core::PointCloud cloud = read_velodyne(scans / (stems[f] + ".bin"));
        write_lidar_file(lidar_file(out, f, kLidarName), cloud);
        if (has_images) write_image(images / (stems[f] + ".png"), out, f, info.cameras[0]);
        const std::vector<LabelBox> frame_boxes = label_frame(f, cloud, labels, next_label);
        if (has_labels) {
            // KITTI has boxes but no per-point labels: the points inside the frame's boxes.
            std::vector<core::PointLabel> point_labels;
            append_labels_from_boxes(cloud, frame_boxes, point_labels);
            write_point_labels(out / "gt" / "points" / (frame_stem(f) + ".bin"), point_labels);
        }
        frame_done();
    }

    if (has_labels) {
        const std::vector<core::Track> tracks = tracks_of(labels, poses, kitti_frames, label_path);
        write_boxes(out / "gt" / "boxes.json", tracks);
        write_sequence_info(out, info, kPointLabelsFromBoxes);
    } else {
        write_sequence_info(out, info);
    }
    write_poses(out, poses);
}

}  // namespace

bool is_tracking_layout(const std::filesystem::path& input) {
    return has_subfolder(input / "velodyne") || has_subfolder(input / "image_02") ||
           std::filesystem::is_directory(input / "oxts") ||
           std::filesystem::is_directory(input / "label_02");
}

void convert_kitti_tracking(const std::filesystem::path& input,
                            const std::filesystem::path& out,
                            const ConvertProgress& progress) {
    const std::filesystem::path velodyne = input / "velodyne";
    if (!has_subfolder(velodyne) || !std::filesystem::is_directory(input / "calib")) {
        throw InputError(input,
                         "not a KITTI tracking folder: expected calib/<seq>.txt and "
                         "velodyne/<seq>/");
    }
    std::vector<std::string> sequences;
    std::size_t total_frames = 0;
    for (const auto& entry : std::filesystem::directory_iterator(velodyne)) {
        if (!entry.is_directory()) continue;
        sequences.push_back(entry.path().filename().string());
        for (const auto& scan : std::filesystem::directory_iterator(entry.path()))
            total_frames += scan.path().extension() == ".bin" ? 1U : 0U;
    }
    std::sort(sequences.begin(), sequences.end());
    std::size_t done = 0;
    for (const std::string& seq : sequences) {
        convert_sequence(input, seq, out / seq, [&] {
            ++done;
            report(progress, static_cast<double>(done) / static_cast<double>(total_frames));
        });
    }
}

}  // namespace zopp::io::kitti
