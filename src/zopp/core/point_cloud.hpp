// SPDX-License-Identifier: MIT
// LiDAR points. The in-memory layout is the on-disk record of docs/formats.md (four float32:
// x, y, z, intensity; 16 bytes, so a point is one aligned SSE load and a file is one memcpy).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace zopp::core {

struct PointXYZI {
    float x = 0.0F;
    float y = 0.0F;
    float z = 0.0F;
    float intensity = 0.0F;
};
static_assert(sizeof(PointXYZI) == 16, "PointXYZI must match the 16-byte on-disk record");

/// The points of one LiDAR sweep, in the frame named by the owner (vehicle frame on disk).
struct PointCloud {
    std::vector<PointXYZI> points;

    [[nodiscard]] std::size_t size() const { return points.size(); }
    [[nodiscard]] bool empty() const { return points.empty(); }

    /// The xyz of point i, without copying.
    [[nodiscard]] Eigen::Map<const Eigen::Vector3f> xyz(std::size_t i) const {
        return Eigen::Map<const Eigen::Vector3f>(&points[i].x);
    }
};

/// The index of the first point whose coordinates or intensity are not finite, or size() if all
/// are finite.
[[nodiscard]] inline std::size_t first_non_finite(std::span<const PointXYZI> points) {
    for (std::size_t i = 0; i < points.size(); ++i) {
        const PointXYZI& p = points[i];
        // x - x is 0 for finite x and NaN for NaN or infinity: one test per field.
        if (!((p.x - p.x) == 0.0F && (p.y - p.y) == 0.0F && (p.z - p.z) == 0.0F &&
              (p.intensity - p.intensity) == 0.0F)) {
            return i;
        }
    }
    return points.size();
}

}  // namespace zopp::core
