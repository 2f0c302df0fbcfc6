// SPDX-License-Identifier: MIT
// DBSCAN's radius from the points' own spacing (docs/lift.md "DBSCAN radius"). A LiDAR samples a
// surface at range r every r x (angular step) along a ring and every r x (beam spacing) across
// rings, more where the surface is oblique to the beams; a fixed radius therefore calls a far or
// sparse object's points noise (nuScenes' 32 beams are 1.33 degrees apart: 0.30 m at 13 m,
// 0.49 m at 21 m). The distance from a point to its k-th nearest neighbour (k = min_points - 1,
// so that a point with that radius is core) measures that spacing on the object itself, for any
// sensor and range: the k-distance of Ester et al. (1996), who read DBSCAN's eps from it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace zopp::lift {

/// Reusable buffers of k_distance_quantile_m: a call allocates nothing once they have grown.
struct KDistanceWorkspace {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> cells;  // (cell key, point), sorted
    std::vector<std::uint64_t> keys;                             // occupied cell keys, sorted
    std::vector<std::uint32_t> start;                            // first slot of each (+ end)
    std::vector<float> samples;
};

/// The quantile q (0.5: the median), over up to max_samples points taken evenly by index, of
/// the distance to the k-th nearest other point; 0 when there are at most k points (or k is 0).
/// Exact (the same value as comparing every pair): the points are hashed into a uniform grid
/// whose cells hold about k points, and each sample searches rings of cells outwards until no
/// unvisited cell can hold a nearer point. Deterministic: the samples depend on the point count
/// only. k must be at most 16 (std::invalid_argument otherwise).
[[nodiscard]] double k_distance_quantile_m(std::span<const Eigen::Vector3f> points,
                                           std::size_t k,
                                           double q,
                                           std::size_t max_samples,
                                           KDistanceWorkspace& workspace);

}  // namespace zopp::lift
