// SPDX-License-Identifier: MIT
// KITTI 3D object (training/calib, velodyne, label_2: one frame per file) and tracking
// (training/calib/0000.txt, velodyne/0000/, label_02/0000.txt, oxts/0000.txt). Boxes outside
// camera 2's view are kept, with a 0 0 0 0 2D box and full truncation.
#include <cmath>
#include <numbers>
#include <string>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/kitti_camera.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::exports {
namespace {

constexpr double kEarthRadiusM = 6378137.0;  // the KITTI devkit's Mercator radius
constexpr const char* kSequenceId = "0000";

// One oxts line: the pose of the IMU (here the Velodyne frame) relative to frame 0's vehicle,
// as latitude/longitude of the devkit's Mercator projection at scale 1 (frame 0 is on the
// equator: its latitude is 0), altitude, roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).
// The other 24 fields (velocities, accelerations, accuracies) are written as 0.
std::string oxts_line(const core::SE3& T) {
    const Eigen::Matrix3d& R = T.rotation();
    const Eigen::Vector3d& t = T.translation();
    const double deg = 180.0 / std::numbers::pi;
    const double lon = t.x() / kEarthRadiusM * deg;
    const double lat = 360.0 / std::numbers::pi * std::atan(std::exp(t.y() / kEarthRadiusM)) - 90.0;
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    std::string line =
        format_text("%.17g %.17g %.17g %.17g %.17g %.17g", lat, lon, t.z(), roll, pitch, yaw);
    for (int i = 0; i < 24; ++i)
        line += " 0";
    return line + "\n";
}

}  // namespace

void write_kitti_object(const ExportRun& run,
                        const ExportOptions& options,
                        const Out& out,
                        const ExportProgress& progress) {
    const KittiCamera camera = kitti_camera(run, options.camera);
    const std::string calib = kitti_calib(camera, /*tracking=*/false);
    const Out root = out / "training";
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        const std::string stem = frame_stem(f);
        std::string labels;
        for (const ExportBox& b : run.frames[f]) {
            const KittiObject object = kitti_object(b.box, camera);
            labels +=
                kitti_fields(b.box, object, b.class_id, format_text("%.2f", object.truncated)) +
                format_text(" %.4f\n", b.score);
        }
        write_export_text(root / "label_2" / (stem + ".txt"), labels);
        write_export_text(root / "calib" / (stem + ".txt"), calib);
        write_velodyne_scan(run, f, root / "velodyne" / (stem + ".bin"));
    });
}

void write_kitti_tracking(const ExportRun& run,
                          const ExportOptions& options,
                          const Out& out,
                          const ExportProgress& progress) {
    const KittiCamera camera = kitti_camera(run, options.camera);
    const Out root = out / "training";
    write_export_text(root / "calib" / (std::string(kSequenceId) + ".txt"),
                      kitti_calib(camera, /*tracking=*/true));
    std::string labels;
    std::string oxts;
    const core::SE3 T_origin = run.poses.front().T_world_vehicle.inverse();
    const core::SE3 T_vehicle_velo = T_velo_vehicle().inverse();
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        for (const ExportBox& b : run.frames[f]) {
            const KittiObject object = kitti_object(b.box, camera);
            const int level = !object.in_view ? 2 : object.truncated > 0.0 ? 1 : 0;
            labels += format_text("%zu %u ", f, b.track_id) +
                      kitti_fields(b.box, object, b.class_id, std::to_string(level)) +
                      format_text(" %.4f\n", b.score);
        }
        oxts += oxts_line(T_origin * run.poses[f].T_world_vehicle * T_vehicle_velo);
    }
    write_export_text(root / "label_02" / (std::string(kSequenceId) + ".txt"), labels);
    write_export_text(root / "oxts" / (std::string(kSequenceId) + ".txt"), oxts);
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        write_velodyne_scan(run, f, root / "velodyne" / kSequenceId / (frame_stem(f) + ".bin"));
    });
}

}  // namespace zopp::io::exports
