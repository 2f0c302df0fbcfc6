// SPDX-License-Identifier: MIT
// One simulated LiDAR return appended to a cloud and its labels, for the tests that trace rays
// against boxes (tests/boxes/sparse_beam_test.cpp, far_ground_test.cpp, beam_table_test.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"

namespace zopp::test {

/// Appends the return at p; a return on the object gets object_class and instance 1, any other
/// return stays unlabelled (background).
inline void add_return(std::vector<core::PointXYZI>& cloud,
                       std::vector<core::PointLabel>& labels,
                       const Eigen::Vector3d& p,
                       std::optional<core::ClassId> object_class) {
    cloud.push_back(
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 0.0F});
    core::PointLabel l;
    if (object_class) {
        l.class_id = static_cast<std::uint16_t>(*object_class);
        l.instance_id = 1;
    }
    labels.push_back(l);
}

}  // namespace zopp::test
