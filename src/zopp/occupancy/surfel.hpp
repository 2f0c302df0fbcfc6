// SPDX-License-Identifier: MIT
// A finished cell of the fused scene: where its surface is, which side is outside, how sure,
// which class.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace zopp::occupancy::detail {

struct Surfel {
    Eigen::Vector3f mean;     ///< world frame (relative to the origin) or box frame
    Eigen::Vector3f outward;  ///< unit mean direction to the sensors
    Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();  ///< of the points about the mean
    std::uint32_t hits = 0;
    std::uint32_t votes = 0;  ///< votes of cls
    std::uint8_t cls = 0;     ///< the labelled class with most votes; 0 = none labelled
};

}  // namespace zopp::occupancy::detail
