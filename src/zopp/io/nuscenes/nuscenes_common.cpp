// SPDX-License-Identifier: MIT
#include "zopp/io/nuscenes/nuscenes_common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io::nuscenes::detail {

Eigen::Matrix4d read_matrix(const JsonField& field, int rows) {
    if (field.array_size() != static_cast<std::size_t>(rows)) {
        field.fail("expected a " + std::to_string(rows) + "x" + std::to_string(rows) + " matrix");
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < rows; ++r) {
        const std::vector<double> row =
            field.at(static_cast<std::size_t>(r)).numbers(static_cast<std::size_t>(rows));
        for (int c = 0; c < rows; ++c)
            m(r, c) = row[static_cast<std::size_t>(c)];
    }
    return m;
}

core::SE3 read_rigid(const JsonField& field) {
    const Eigen::Matrix4d m = read_matrix(field, 4);
    if (!core::check_rigid(m, 1e-5).ok) field.fail("not a rigid transform");
    return core::SE3::from_matrix(m);
}

core::SE3 read_quaternion_pose(const JsonField& field) {
    const std::vector<double> q = field["rotation"].numbers(4);
    const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
    if (std::abs(quaternion.norm() - 1.0) > 1e-4) field["rotation"].fail("not a unit quaternion");
    return {quaternion.normalized().toRotationMatrix(), field["translation"].vector3()};
}

core::PointCloud lidar_to_vehicle(const std::filesystem::path& file,
                                  const std::vector<float>& values,
                                  std::size_t stride,
                                  const core::SE3& T_vehicle_lidar) {
    if (values.empty() || values.size() % stride != 0) {
        throw InputError(file, "expected float32 records of " + std::to_string(stride) + " values");
    }
    core::PointCloud cloud;
    cloud.points.reserve(values.size() / stride);
    for (std::size_t i = 0; i < values.size(); i += stride) {
        const Eigen::Vector3d p =
            T_vehicle_lidar * Eigen::Vector3f(values[i], values[i + 1], values[i + 2]);
        cloud.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(p.z()), values[i + 3]});
    }
    if (core::first_non_finite(cloud.points) != cloud.size()) {
        throw InputError(file, "a point is not finite");
    }
    return cloud;
}

// An absolute path or a ".." would read (and copy into the output) a file from elsewhere.
std::filesystem::path sample_file(const std::filesystem::path& input, const JsonField& field) {
    const std::filesystem::path relative(field.nonempty_string());
    if (relative.is_absolute() || std::any_of(relative.begin(), relative.end(),
                                              [](const auto& part) { return part == ".."; })) {
        field.fail("\"" + relative.string() + "\" is not a path inside the sample folder");
    }
    return input / relative;
}

NpyArray read_npy(const std::filesystem::path& file) {
    try {
        return decode_npy(read_file_bytes(file));
    } catch (const std::invalid_argument& error) {
        throw InputError(file, error.what());
    }
}

}  // namespace zopp::io::nuscenes::detail
