// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_record.hpp"

#include <array>

#include <Eigen/Core>

namespace zopp::io::waymo::detail {

// CameraName.Name and LaserName.Name of dataset.proto.
std::string camera_name(int id) {
    static const std::array<const char*, 9> names = {"UNKNOWN",     "FRONT",     "FRONT_LEFT",
                                                     "FRONT_RIGHT", "SIDE_LEFT", "SIDE_RIGHT",
                                                     "REAR_LEFT",   "REAR",      "REAR_RIGHT"};
    if (id >= 0 && id < static_cast<int>(names.size())) return names[static_cast<std::size_t>(id)];
    return "CAMERA_" + std::to_string(id);
}
std::string laser_name(int id) {
    static const std::array<const char*, 6> names = {"UNKNOWN",   "TOP",        "FRONT",
                                                     "SIDE_LEFT", "SIDE_RIGHT", "REAR"};
    if (id >= 0 && id < static_cast<int>(names.size())) return names[static_cast<std::size_t>(id)];
    return "LASER_" + std::to_string(id);
}

core::SE3 read_transform(const RecordContext& where,
                         const wire::Matrix4& matrix,
                         const std::string& field) {
    if (matrix.values_size() != 16) {
        where.fail(field + ": expected 16 numbers (4x4 row-major), got " +
                   std::to_string(matrix.values_size()));
    }
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m(r, c) = matrix.values(r * 4 + c);
    const core::RigidCheck check = core::check_rigid(m);
    if (!check.ok) where.fail(field + ": not a rigid transform");
    return core::SE3::from_matrix(m);
}

}  // namespace zopp::io::waymo::detail
