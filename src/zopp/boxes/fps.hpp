// SPDX-License-Identifier: MIT
// Farthest-point sampling (paper 3.3: "we randomly select a set of points with FPS sampling"):
// keeps the shape's extent while bounding the cost of the fits, and evens out the density
// differences between near and far scans of an aggregated object.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace zopp::boxes {

/// Indices of up to k points chosen by farthest-point sampling, starting from the point farthest
/// from the centroid (deterministic, no random seed). All indices when k >= points.size().
/// O(n k) time; `scratch` is resized to n and reused across calls.
[[nodiscard]] std::vector<std::size_t> farthest_point_sampling(
    std::span<const Eigen::Vector3d> points, std::size_t k, std::vector<double>& scratch);

}  // namespace zopp::boxes
