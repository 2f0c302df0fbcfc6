// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_calibration.hpp"

#include <Eigen/Core>

namespace zopp::io::waymo::detail {
namespace {

// Waymo's camera frame has x forward, y left, z up; zopp's (OpenCV) has x right, y down,
// z forward. Columns of R_waymo_opencv are the OpenCV axes in Waymo camera coordinates:
// x_cv = -y_w, y_cv = -z_w, z_cv = x_w.
const core::SE3& T_waymocam_opencv() {
    static const core::SE3 transform = [] {
        Eigen::Matrix3d rotation;
        rotation << 0, 0, 1, -1, 0, 0, 0, -1, 0;
        return core::SE3(rotation, Eigen::Vector3d::Zero());
    }();
    return transform;
}

}  // namespace

Calibration read_calibration(const RecordContext& where, const wire::Context& context) {
    Calibration calibration;
    calibration.name = context.name();
    std::map<int, const wire::CameraCalib*> by_id;
    for (const wire::CameraCalib& camera : context.camera_calibrations()) {
        if (!by_id.emplace(camera.camera(), &camera).second) {
            where.fail("context.camera_calibrations: camera " + camera_name(camera.camera()) +
                       " calibrated twice");
        }
    }
    for (const auto& [id, camera] : by_id) {
        const std::string field = "context.camera_calibrations[" + camera_name(id) + "]";
        if (camera->intrinsic_size() != 9) {
            where.fail(field + ".intrinsic: expected 9 numbers, got " +
                       std::to_string(camera->intrinsic_size()));
        }
        if (camera->width() <= 0 || camera->height() <= 0) where.fail(field + ": no image size");
        const auto& k = camera->intrinsic();
        if (!(k[0] > 0.0 && k[1] > 0.0))
            where.fail(field + ".intrinsic: focal lengths not positive");
        core::Distortion distortion;
        distortion.model = core::DistortionModel::kRadialTangential;
        distortion.k1 = k[4];
        distortion.k2 = k[5];
        distortion.p1 = k[6];
        distortion.p2 = k[7];
        distortion.k3 = k[8];
        const core::SE3 T_vehicle_waymocam =
            read_transform(where, camera->extrinsic(), field + ".extrinsic");
        calibration.camera_ids.push_back(id);
        calibration.cameras.push_back({camera_name(id),
                                       core::PinholeCamera(camera->width(), camera->height(),
                                                           {k[0], k[1], k[2], k[3]}, distortion),
                                       T_vehicle_waymocam * T_waymocam_opencv()});
    }
    for (const wire::LaserCalib& laser : context.laser_calibrations()) {
        const std::string field = "context.laser_calibrations[" + laser_name(laser.laser()) + "]";
        LaserCalibration out;
        out.name = laser_name(laser.laser());
        out.T_vehicle_laser = read_transform(where, laser.extrinsic(), field + ".extrinsic");
        out.beam_inclinations.assign(laser.beam_inclinations().begin(),
                                     laser.beam_inclinations().end());
        out.inclination_min = laser.beam_inclination_min();
        out.inclination_max = laser.beam_inclination_max();
        if (!calibration.lasers.emplace(laser.laser(), std::move(out)).second) {
            where.fail(field + ": laser calibrated twice");
        }
    }
    return calibration;
}

}  // namespace zopp::io::waymo::detail
