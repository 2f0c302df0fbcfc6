// SPDX-License-Identifier: MIT
// Depth-size consistency of an instance's DBSCAN clusters (docs/lift.md "Depth-size
// consistency"). A camera mask covers its object and, at its rim, whatever shows around it; the
// points that land in the mask lie within the mask's angular extent. The object fills its mask,
// so at the object's depth that angle times the depth is the object's size. A cluster whose
// nearest point lies so far that the instance's angular extent there would make the object larger
// than any object of its class can be is background seen through the mask (a wall 20 m behind a
// pedestrian), not the object. Any camera and LiDAR: the test uses angles and the class's
// physical limits only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/lift/class_extent.hpp"

namespace zopp::lift {

/// Reusable per-call buffers (no allocation once grown).
struct SizeFilterWorkspace {
    std::vector<float> cluster_min_range_m;
    std::vector<std::uint32_t> cluster_points;
    std::vector<std::uint32_t> parent;  // split_clusters_wider_than's union-find
    std::vector<std::int32_t> relabel;  // its new label per component root
};

/// For DBSCAN labels of one instance's points (-1 noise, 0 .. num_clusters - 1), sets
/// rejected[c] = 1 for every cluster c with
///   angle_v x r_c > margin x extent.height_m  or  angle_h x r_c > margin x extent.diagonal_m,
/// where angle_v and angle_h are the elevation and azimuth spans of the instance's clustered
/// points seen from `viewpoint` (the cameras' centre, vehicle frame) and r_c is the horizontal
/// distance of the cluster's nearest point from it. `rejected` is resized to num_clusters.
/// Returns the number of rejected clusters.
std::size_t reject_oversized_clusters(std::span<const Eigen::Vector3f> points,
                                      std::span<const std::int32_t> labels,
                                      std::int32_t num_clusters,
                                      const Eigen::Vector3f& viewpoint,
                                      const ClassExtent& extent,
                                      double margin,
                                      std::vector<std::uint8_t>& rejected,
                                      SizeFilterWorkspace& workspace);

/// Depth-gap consistency (docs/lift.md, session 6): no object of the class is deeper than its
/// footprint's diagonal, so a cluster whose nearest point lies more than extent.diagonal_m
/// (horizontal distance from `viewpoint`) behind the nearest point of the instance's largest
/// cluster (the largest not rejected yet; ties: the lower label) cannot be part of that object:
/// it is background seen through the mask's rim. Sets rejected[c] = 1 for those clusters
/// (others untouched; `rejected` holds num_clusters entries, e.g. from
/// reject_oversized_clusters). Returns the number it rejected.
std::size_t reject_clusters_behind(std::span<const Eigen::Vector3f> points,
                                   std::span<const std::int32_t> labels,
                                   std::int32_t num_clusters,
                                   const Eigen::Vector3f& viewpoint,
                                   const ClassExtent& extent,
                                   std::vector<std::uint8_t>& rejected,
                                   SizeFilterWorkspace& workspace);

/// Where DBSCAN's radius exceeds an object's size (session 8): an instance of a few returns has
/// a k-distance as large as the gaps between them, so DBSCAN with that radius joins returns
/// tens of metres apart into one cluster, and the depth-gap test above sees nothing to compare.
/// No object of the class holds two returns farther apart than `link_m` (its footprint
/// diagonal) with nothing of it between, so each cluster is split into its single-linkage
/// components at `link_m`; the size and depth-gap tests then judge the pieces. New labels are
/// numbered by each piece's lowest point index (deterministic); noise (-1) is untouched.
/// O(n^2) in the instance's clustered points: it is called only where the radius exceeds
/// link_m, which takes a median (min_points - 1)-th neighbour distance of link_m / 3 or more,
/// i.e. a sparse instance; above kMaxSplitPoints points it does nothing. Returns the new
/// number of clusters.
inline constexpr std::size_t kMaxSplitPoints = 4096;
std::int32_t split_clusters_wider_than(std::span<const Eigen::Vector3f> points,
                                       std::span<std::int32_t> labels,
                                       std::int32_t num_clusters,
                                       double link_m,
                                       SizeFilterWorkspace& workspace);

}  // namespace zopp::lift
