// SPDX-License-Identifier: MIT
// KITTI's view of a zopp box: the label fields in camera 2 (location = bottom centre,
// rotation_y about the camera's y axis, alpha) and the 2D box projected into the image.
// Shared by the object and tracking writers.
#pragma once

#include <filesystem>
#include <string>

#include "zopp/core/camera.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/io/export/export_run.hpp"

namespace zopp::io::exports {

/// The camera playing KITTI's camera 2 (its rectified frame is the camera's own frame).
struct KittiCamera {
    core::SE3 T_camera_vehicle;
    core::Intrinsics K;
    int width_px = 0;
    int height_px = 0;
};

/// The named camera, or the sequence's first one. Throws InputError (sequence.json) if none.
[[nodiscard]] KittiCamera kitti_camera(const ExportRun& run, const std::string& name);

struct KittiObject {
    Eigen::Vector3d bottom_camera = Eigen::Vector3d::Zero();  ///< bottom-face centre
    double rotation_y = 0.0;
    double alpha = 0.0;
    double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;  ///< 2D box, 0s when out of view
    bool in_view = false;
    double truncated = 1.0;  ///< share of the projected box outside the image (1: out of view)
};

[[nodiscard]] KittiObject kitti_object(const core::Box3& box_vehicle, const KittiCamera& camera);

/// KITTI's type of a class: Car, Truck, Pedestrian, Cyclist (bicyclist); the other classes as
/// their zopp name with a capital (Bus, Other_vehicle, Sign, ...), which zopp's reader reads back.
[[nodiscard]] std::string kitti_type(core::ClassId id);

/// "type truncated occluded alpha left top right bottom h w l x y z rotation_y" (truncation as
/// given: a fraction in the object layout, a level in tracking).
[[nodiscard]] std::string kitti_fields(const core::Box3& box,
                                       const KittiObject& object,
                                       core::ClassId id,
                                       const std::string& truncated);

/// calib text: P0..P3 = K [I | 0], the identity rectification, Tr velo -> camera, Tr imu -> velo
/// (identity). tracking: the tracking layout's keys (R_rect, Tr_velo_cam, Tr_imu_velo).
[[nodiscard]] std::string kitti_calib(const KittiCamera& camera, bool tracking);

/// KITTI's Velodyne frame: zopp's vehicle frame raised by the published mounting height.
[[nodiscard]] core::SE3 T_velo_vehicle();

/// Writes a frame's points (every LiDAR; read from the sequence unless cloud is given) as a
/// KITTI Velodyne .bin to path. The kitti, kitti-tracking, cvat, semantickitti and nuScenes
/// mmdet3d scans of one frame are the same bytes: within one export, later calls for a frame
/// hard-link the first file (a copy where the file system has no hard links).
void write_velodyne_scan(const ExportRun& run,
                         std::size_t frame,
                         const std::filesystem::path& path,
                         const core::PointCloud* cloud = nullptr);

}  // namespace zopp::io::exports
