// SPDX-License-Identifier: MIT
#include "zopp/io/export/kitti_camera.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "zopp/core/angle.hpp"
#include "zopp/core/box.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/kitti/kitti_convert.hpp"

namespace zopp::io::exports {
namespace {

constexpr double kNearPlaneM = 0.1;  // corners closer than this are clipped before projection

// The corners in front of the near plane, plus the points where the box's edges cross it.
std::vector<Eigen::Vector3d> visible_points(const std::array<Eigen::Vector3d, 8>& c) {
    static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                          {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    std::vector<Eigen::Vector3d> out;
    for (const Eigen::Vector3d& p : c)
        if (p.z() >= kNearPlaneM) out.push_back(p);
    for (const auto& [a, b] : kEdges) {
        const double za = c[static_cast<std::size_t>(a)].z() - kNearPlaneM;
        const double zb = c[static_cast<std::size_t>(b)].z() - kNearPlaneM;
        if ((za < 0.0) == (zb < 0.0)) continue;
        const double t = za / (za - zb);
        out.push_back(c[static_cast<std::size_t>(a)] +
                      t * (c[static_cast<std::size_t>(b)] - c[static_cast<std::size_t>(a)]));
    }
    return out;
}

void project_box(const std::array<Eigen::Vector3d, 8>& corners_camera,
                 const KittiCamera& camera,
                 KittiObject& object) {
    const std::vector<Eigen::Vector3d> points = visible_points(corners_camera);
    if (points.empty()) return;  // wholly behind the camera
    double u0 = std::numeric_limits<double>::max(), v0 = u0;
    double u1 = -u0, v1 = -u0;
    for (const Eigen::Vector3d& p : points) {
        const double u = camera.K.fx * p.x() / p.z() + camera.K.cx;
        const double v = camera.K.fy * p.y() / p.z() + camera.K.cy;
        u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    const double w = camera.width_px - 1.0;
    const double h = camera.height_px - 1.0;
    const double cu0 = std::clamp(u0, 0.0, w), cu1 = std::clamp(u1, 0.0, w);
    const double cv0 = std::clamp(v0, 0.0, h), cv1 = std::clamp(v1, 0.0, h);
    if (!(cu1 > cu0 && cv1 > cv0)) return;  // projects outside the image
    object.in_view = true;
    object.left = cu0, object.top = cv0, object.right = cu1, object.bottom = cv1;
    const double full = (u1 - u0) * (v1 - v0);
    object.truncated =
        full > 0.0 ? std::clamp(1.0 - (cu1 - cu0) * (cv1 - cv0) / full, 0.0, 1.0) : 0.0;
}

}  // namespace

core::SE3 T_velo_vehicle() {
    return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -kitti::kVelodyneHeightM)};
}

void write_velodyne_scan(const ExportRun& run,
                         std::size_t frame,
                         const std::filesystem::path& path,
                         const core::PointCloud* cloud) {
    {
        const std::lock_guard lock(run.scans->mutex);
        const auto it = run.scans->first.find(frame);
        if (it != run.scans->first.end()) {
            std::error_code error;
            std::filesystem::create_hard_link(it->second, path, error);
            if (error == std::errc::no_such_file_or_directory) {  // the folder, made on demand
                std::filesystem::create_directories(path.parent_path());
                std::filesystem::create_hard_link(it->second, path, error);
            }
            if (error) std::filesystem::copy_file(it->second, path);
            return;
        }
    }
    const core::PointCloud points =
        transform_cloud(T_velo_vehicle(), cloud != nullptr ? *cloud : run.read_points(frame));
    write_export_records(path, points.points);
    const std::lock_guard lock(run.scans->mutex);
    run.scans->first.emplace(frame, path);
}

KittiCamera kitti_camera(const ExportRun& run, const std::string& name) {
    const std::filesystem::path file = run.sequence / "sequence.json";
    if (run.info.cameras.empty()) {
        throw InputError(file, "the sequence has no camera: KITTI needs one as camera 2");
    }
    const auto it = std::find_if(run.info.cameras.begin(), run.info.cameras.end(),
                                 [&](const core::CameraSensor& c) { return c.name == name; });
    if (!name.empty() && it == run.info.cameras.end()) {
        throw InputError(file, "no camera named \"" + name + "\"");
    }
    const core::CameraSensor& camera = name.empty() ? run.info.cameras.front() : *it;
    return {camera.T_vehicle_camera.inverse(), camera.model.intrinsics(), camera.model.width_px(),
            camera.model.height_px()};
}

KittiObject kitti_object(const core::Box3& box, const KittiCamera& camera) {
    KittiObject object;
    const Eigen::Matrix3d& R = camera.T_camera_vehicle.rotation();
    const Eigen::Vector3d center = camera.T_camera_vehicle * box.center;
    // KITTI's reader takes the bottom centre h/2 below the centre along camera +y, and the
    // heading as the direction (cos ry, 0, -sin ry) of the camera's xz plane: pick the direction
    // of that plane whose vehicle-frame azimuth is the box's heading (exact for any camera pitch).
    object.bottom_camera = center + Eigen::Vector3d(0.0, box.size.z() / 2.0, 0.0);
    const double c = std::cos(box.heading_rad), s = std::sin(box.heading_rad);
    const Eigen::Vector3d m = R * Eigen::Vector3d(-s, c, 0.0);
    double ry = std::atan2(m.x(), m.z());
    const Eigen::Vector3d forward = R * Eigen::Vector3d(c, s, 0.0);
    if (std::cos(ry) * forward.x() - std::sin(ry) * forward.z() < 0.0) ry += std::numbers::pi;
    object.rotation_y = core::wrap_angle_rad(ry);
    object.alpha = core::wrap_angle_rad(object.rotation_y - std::atan2(center.x(), center.z()));
    std::array<Eigen::Vector3d, 8> corners = core::box_corners(box);
    for (Eigen::Vector3d& p : corners)
        p = camera.T_camera_vehicle * p;
    project_box(corners, camera, object);
    return object;
}

std::string kitti_type(core::ClassId id) {
    using core::ClassId;
    switch (id) {
        case ClassId::kCar:
            return "Car";
        case ClassId::kTruck:
            return "Truck";
        case ClassId::kPedestrian:
            return "Pedestrian";
        case ClassId::kBicyclist:
            return "Cyclist";
        default: {
            std::string name(core::class_name(id));
            name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
            return name;
        }
    }
}

std::string kitti_fields(const core::Box3& box,
                         const KittiObject& o,
                         core::ClassId id,
                         const std::string& truncated) {
    return kitti_type(id) + " " + truncated +
           format_text(" 0 %.6f %.2f %.2f %.2f %.2f %.6f %.6f %.6f %.6f %.6f %.6f %.6f", o.alpha,
                       o.left, o.top, o.right, o.bottom, box.size.z(), box.size.y(), box.size.x(),
                       o.bottom_camera.x(), o.bottom_camera.y(), o.bottom_camera.z(), o.rotation_y);
}

std::string kitti_calib(const KittiCamera& camera, bool tracking) {
    const auto row = [](const std::string& key, const std::vector<double>& v) {
        std::string line = key;
        for (const double x : v)
            line += format_text(" %.12e", x);
        return line + "\n";
    };
    const core::Intrinsics& K = camera.K;
    const std::vector<double> P = {K.fx, 0, K.cx, 0, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
    const core::SE3 T = camera.T_camera_vehicle * T_velo_vehicle().inverse();
    std::vector<double> Tr, I3 = {1, 0, 0, 0, 1, 0, 0, 0, 1},
                            I34 = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            Tr.push_back(T.rotation()(r, c));
        Tr.push_back(T.translation()(r));
    }
    std::string text;
    for (int i = 0; i < 4; ++i)
        text += row("P" + std::to_string(i) + ":", P);
    text += row(tracking ? "R_rect" : "R0_rect:", I3);
    text += row(tracking ? "Tr_velo_cam" : "Tr_velo_to_cam:", Tr);
    text += row(tracking ? "Tr_imu_velo" : "Tr_imu_to_velo:", I34);
    return text;
}

}  // namespace zopp::io::exports
