// SPDX-License-Identifier: MIT
// The one internal box type every export writer reads (docs/exports.md), and the run it comes
// from: a run's boxes.json and per-point labels, with the sequence's calibration, poses and
// LiDAR frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/sequence.hpp"

namespace zopp::io::exports {

/// One box of one frame: what every format is written from.
struct ExportBox {
    std::size_t frame = 0;
    core::Box3 box;  ///< vehicle frame of its frame: centre, (l, w, h), yaw CCW from +x
    Eigen::Vector3d velocity_world_mps = Eigen::Vector3d::Zero();  ///< world frame
    core::ClassId class_id = core::ClassId::kUnlabeled;
    double score = 1.0;
    std::uint32_t track_id = 0;
    core::MotionState motion = core::MotionState::kStatic;
    std::uint32_t num_points = 0;
};

/// A box in the world frame: its centre and its rotation (the vehicle's rotation times the
/// box's yaw about the vehicle's z), and the yaw of its heading in the world's xy plane.
struct WorldBox {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    double yaw_rad = 0.0;
};

[[nodiscard]] WorldBox to_world(const ExportBox& box, const core::FramePose& pose);

/// The velocity of a box in the velocity's frame of its frame (vehicle axes; the ego motion
/// is not subtracted).
[[nodiscard]] Eigen::Vector3d velocity_in_vehicle(const ExportBox& box,
                                                  const core::FramePose& pose);

/// The boxes of tracks, per frame (frame_count lists; within a frame by track id, then order).
/// Velocities: central differences of the world centres over the track's neighbouring boxes
/// (one-sided at its ends), zero for static tracks and one-box tracks.
[[nodiscard]] std::vector<std::vector<ExportBox>> export_boxes(
    const std::vector<core::Track>& tracks, const std::vector<core::FramePose>& poses);

/// The first file written for each frame's Velodyne scan in this export (see
/// write_velodyne_scan), shared by the copies of an ExportRun.
struct ScanCache {
    std::mutex mutex;
    std::map<std::size_t, std::filesystem::path> first;
};

/// What a writer needs: metadata and boxes up front, frames read on demand.
struct ExportRun {
    std::filesystem::path sequence;
    std::filesystem::path run;
    core::SequenceInfo info;
    std::vector<core::FramePose> poses;
    std::vector<std::vector<ExportBox>> frames;  ///< boxes per frame
    std::shared_ptr<ScanCache> scans = std::make_shared<ScanCache>();

    /// Every LiDAR of a frame concatenated in sequence.json order (the order of points/*.bin),
    /// in the vehicle frame.
    [[nodiscard]] core::PointCloud read_points(std::size_t frame) const;
    /// run/points/NNNNNN.bin of a frame, checked against the frame's point count. Throws
    /// InputError if the run has no per-point labels.
    [[nodiscard]] std::vector<core::PointLabel> read_labels(std::size_t frame,
                                                            std::size_t points) const;
};

/// Reads run/boxes.json and the sequence (sequence.json, poses.json).
[[nodiscard]] ExportRun load_export_run(const std::filesystem::path& run,
                                        const std::filesystem::path& sequence);

/// Options some writers take.
struct ExportOptions {
    std::string camera;                   ///< KITTI's camera 2 (empty: the sequence's first camera)
    std::size_t mcap_max_points = 32768;  ///< points per frame in MCAP (0 = all), strided
};

using ExportProgress = std::function<void(double fraction_done)>;

}  // namespace zopp::io::exports
