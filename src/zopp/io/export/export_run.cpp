// SPDX-License-Identifier: MIT
#include "zopp/io/export/export_run.hpp"

#include <algorithm>
#include <cmath>

#include "zopp/core/angle.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::exports {

WorldBox to_world(const ExportBox& box, const core::FramePose& pose) {
    const core::SE3 T_world_box = pose.T_world_vehicle * box.box.pose();
    WorldBox out;
    out.center = T_world_box.translation();
    out.rotation = Eigen::Quaterniond(T_world_box.rotation()).normalized();
    const Eigen::Vector3d forward = T_world_box.rotation().col(0);
    out.yaw_rad = core::wrap_angle_rad(std::atan2(forward.y(), forward.x()));
    return out;
}

Eigen::Vector3d velocity_in_vehicle(const ExportBox& box, const core::FramePose& pose) {
    return pose.T_world_vehicle.rotation().transpose() * box.velocity_world_mps;
}

namespace {

Eigen::Vector3d world_center(const core::TrackBox& box, const std::vector<core::FramePose>& poses) {
    return poses[box.frame].T_world_vehicle * box.box.center;
}

// Central difference over the neighbouring boxes of the track (one-sided at the ends).
Eigen::Vector3d track_velocity(const core::Track& track,
                               std::size_t i,
                               const std::vector<core::FramePose>& poses) {
    if (track.motion == core::MotionState::kStatic || track.boxes.size() < 2) {
        return Eigen::Vector3d::Zero();
    }
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = std::min(i + 1, track.boxes.size() - 1);
    const double dt =
        poses[track.boxes[b].frame].timestamp_s - poses[track.boxes[a].frame].timestamp_s;
    if (!(dt > 0.0)) return Eigen::Vector3d::Zero();
    return (world_center(track.boxes[b], poses) - world_center(track.boxes[a], poses)) / dt;
}

}  // namespace

std::vector<std::vector<ExportBox>> export_boxes(const std::vector<core::Track>& tracks,
                                                 const std::vector<core::FramePose>& poses) {
    std::vector<std::vector<ExportBox>> frames(poses.size());
    std::vector<const core::Track*> by_id;
    for (const core::Track& track : tracks)
        by_id.push_back(&track);
    std::stable_sort(by_id.begin(), by_id.end(),
                     [](const core::Track* a, const core::Track* b) { return a->id < b->id; });
    for (const core::Track* track : by_id) {
        for (std::size_t i = 0; i < track->boxes.size(); ++i) {
            const core::TrackBox& box = track->boxes[i];
            ExportBox out;
            out.frame = box.frame;
            out.box = box.box;
            out.velocity_world_mps = track_velocity(*track, i, poses);
            out.class_id = track->class_id;
            out.score = box.score;
            out.track_id = track->id;
            out.motion = track->motion;
            out.num_points = box.num_points;
            frames.at(box.frame).push_back(out);
        }
    }
    return frames;
}

core::PointCloud ExportRun::read_points(std::size_t frame) const {
    core::PointCloud all;
    for (const core::LidarSensor& lidar : info.lidars) {
        const core::PointCloud cloud = read_lidar_file(lidar_file(sequence, frame, lidar.name));
        all.points.insert(all.points.end(), cloud.points.begin(), cloud.points.end());
    }
    return all;
}

std::vector<core::PointLabel> ExportRun::read_labels(std::size_t frame, std::size_t points) const {
    const std::filesystem::path path = run / "points" / (frame_stem(frame) + ".bin");
    if (!std::filesystem::exists(path)) {
        throw InputError(path, "no per-point labels for this frame (run the lift stage first)");
    }
    return read_point_labels(path, points);
}

ExportRun load_export_run(const std::filesystem::path& run, const std::filesystem::path& sequence) {
    ExportRun out;
    out.run = run;
    out.sequence = sequence;
    const SequenceReader reader(sequence);
    out.info = reader.info();
    out.poses = reader.poses();
    const std::filesystem::path boxes = run / "boxes.json";
    if (!std::filesystem::exists(boxes)) {
        throw InputError(boxes, "file not found (run the boxes stage first)");
    }
    out.frames = export_boxes(read_boxes(boxes, out.info.frame_count), out.poses);
    return out;
}

}  // namespace zopp::io::exports
