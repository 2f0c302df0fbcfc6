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
#include <span>
#include <vector>

#include <Eigen/Core>

namespace zopp::lift {

/// The median, over up to max_samples points taken evenly by index, of the distance to the k-th
/// nearest other point; 0 when there are at most k points. `scratch` is reused (no allocation
/// once grown). Deterministic: the samples depend on the point count only.
[[nodiscard]] double median_k_distance_m(std::span<const Eigen::Vector3f> points,
                                         std::size_t k,
                                         std::size_t max_samples,
                                         std::vector<float>& scratch,
                                         std::vector<float>& samples);

}  // namespace zopp::lift
