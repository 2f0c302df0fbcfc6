// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/range_image.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace zopp::io::waymo {

std::vector<double> row_inclinations_rad(const std::vector<double>& beam_inclinations,
                                         double inclination_min_rad,
                                         double inclination_max_rad,
                                         int height) {
    const auto rows = static_cast<std::size_t>(height);
    std::vector<double> ascending(rows);
    if (!beam_inclinations.empty()) {
        ascending = beam_inclinations;
    } else {
        const double span = inclination_max_rad - inclination_min_rad;
        for (std::size_t i = 0; i < rows; ++i) {
            ascending[i] = inclination_min_rad +
                           (static_cast<double>(i) + 0.5) / static_cast<double>(rows) * span;
        }
    }
    // Row 0 is the top beam: the calibration's ascending order reversed.
    return {ascending.rbegin(), ascending.rend()};
}

namespace {

core::SE3 pose_from_euler(const RangeTensor& pose, int row, int col) {
    // roll, pitch, yaw as 3-2-1 (z-y-x) Euler angles: R = Rz(yaw) Ry(pitch) Rx(roll).
    const double roll = pose.at(row, col, 0);
    const double pitch = pose.at(row, col, 1);
    const double yaw = pose.at(row, col, 2);
    const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    return {rotation,
            Eigen::Vector3d(pose.at(row, col, 3), pose.at(row, col, 4), pose.at(row, col, 5))};
}

}  // namespace

void append_range_image_points(const RangeTensor& range_image,
                               const std::vector<double>& row_inclinations_rad,
                               const core::SE3& T_vehicle_laser,
                               const RangeTensor* pixel_pose,
                               const core::SE3& T_world_vehicle,
                               core::PointCloud& cloud) {
    const int height = range_image.height;
    const int width = range_image.width;
    const Eigen::Matrix3d& R = T_vehicle_laser.rotation();
    const double azimuth_correction = std::atan2(R(1, 0), R(0, 0));
    std::vector<double> cos_az(static_cast<std::size_t>(width));
    std::vector<double> sin_az(static_cast<std::size_t>(width));
    for (int c = 0; c < width; ++c) {
        const double ratio = (static_cast<double>(width - c) - 0.5) / static_cast<double>(width);
        const double azimuth = (ratio * 2.0 - 1.0) * std::numbers::pi - azimuth_correction;
        cos_az[static_cast<std::size_t>(c)] = std::cos(azimuth);
        sin_az[static_cast<std::size_t>(c)] = std::sin(azimuth);
    }
    const core::SE3 T_vehicle_world = T_world_vehicle.inverse();
    // Per-cell poses are the same down a column (one firing time per azimuth), so the composed
    // transform is cached per column and rebuilt only when a cell's six values differ.
    struct CachedPose {
        std::array<float, 6> key{};
        bool valid = false;
        core::SE3 T_frame_laser;
    };
    std::vector<CachedPose> column_pose(pixel_pose != nullptr ? static_cast<std::size_t>(width)
                                                              : 0);
    cloud.points.reserve(cloud.points.size() + static_cast<std::size_t>(height * width));
    for (int r = 0; r < height; ++r) {
        const double inclination = row_inclinations_rad[static_cast<std::size_t>(r)];
        const double cos_incl = std::cos(inclination);
        const double sin_incl = std::sin(inclination);
        for (int c = 0; c < width; ++c) {
            const float range_m = range_image.at(r, c, 0);
            if (!(range_m > 0.0F)) continue;  // no return (Waymo writes -1 or 0)
            const double range = range_m;
            const auto ci = static_cast<std::size_t>(c);
            const Eigen::Vector3d p_laser(range * cos_az[ci] * cos_incl,
                                          range * sin_az[ci] * cos_incl, range * sin_incl);
            Eigen::Vector3d p_vehicle;
            if (pixel_pose != nullptr) {
                CachedPose& cached = column_pose[ci];
                std::array<float, 6> key;
                for (int k = 0; k < 6; ++k)
                    key[static_cast<std::size_t>(k)] = pixel_pose->at(r, c, k);
                if (!cached.valid || key != cached.key) {
                    cached.key = key;
                    cached.valid = true;
                    cached.T_frame_laser =
                        T_vehicle_world * pose_from_euler(*pixel_pose, r, c) * T_vehicle_laser;
                }
                p_vehicle = cached.T_frame_laser * p_laser;
            } else {
                p_vehicle = T_vehicle_laser * p_laser;
            }
            cloud.points.push_back({static_cast<float>(p_vehicle.x()),
                                    static_cast<float>(p_vehicle.y()),
                                    static_cast<float>(p_vehicle.z()),
                                    range_image.channels > 1 ? range_image.at(r, c, 1) : 0.0F});
        }
    }
}

}  // namespace zopp::io::waymo
