// SPDX-License-Identifier: MIT
#include "zopp/lift/size_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zopp/core/union_find.hpp"

namespace zopp::lift {

std::size_t reject_oversized_clusters(std::span<const Eigen::Vector3f> points,
                                      std::span<const std::int32_t> labels,
                                      std::int32_t num_clusters,
                                      const Eigen::Vector3f& viewpoint,
                                      const ClassExtent& extent,
                                      double margin,
                                      std::vector<std::uint8_t>& rejected,
                                      SizeFilterWorkspace& ws) {
    const auto clusters = static_cast<std::size_t>(std::max(num_clusters, 0));
    rejected.assign(clusters, 0U);
    if (clusters == 0 || (std::isinf(extent.height_m) && std::isinf(extent.diagonal_m))) return 0;
    // The mean horizontal direction: azimuths are measured from it, so an instance behind the
    // vehicle (azimuth near +-pi) has no wrap-around.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < points.size(); ++i)
        if (labels[i] >= 0) mean += (points[i] - viewpoint).head<2>().cast<double>();
    if (!(mean.squaredNorm() > 0.0)) return 0;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double el_lo = kInf, el_hi = -kInf, az_lo = kInf, az_hi = -kInf;
    ws.cluster_min_range_m.assign(clusters, std::numeric_limits<float>::infinity());
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (labels[i] < 0) continue;
        const Eigen::Vector3d d = (points[i] - viewpoint).cast<double>();
        const double r = std::sqrt(d.x() * d.x() + d.y() * d.y());
        const double el = std::atan2(d.z(), r);
        const double az =
            std::atan2(mean.x() * d.y() - mean.y() * d.x(), mean.x() * d.x() + mean.y() * d.y());
        el_lo = std::min(el_lo, el);
        el_hi = std::max(el_hi, el);
        az_lo = std::min(az_lo, az);
        az_hi = std::max(az_hi, az);
        float& r_min = ws.cluster_min_range_m[static_cast<std::size_t>(labels[i])];
        r_min = std::min(r_min, static_cast<float>(r));
    }
    std::size_t count = 0;
    for (std::size_t c = 0; c < clusters; ++c) {
        const double r = ws.cluster_min_range_m[c];
        const bool too_tall = (el_hi - el_lo) * r > margin * extent.height_m;
        const bool too_wide = (az_hi - az_lo) * r > margin * extent.diagonal_m;
        rejected[c] = too_tall || too_wide ? 1 : 0;
        count += rejected[c];
    }
    return count;
}

std::size_t reject_clusters_behind(std::span<const Eigen::Vector3f> points,
                                   std::span<const std::int32_t> labels,
                                   std::int32_t num_clusters,
                                   const Eigen::Vector3f& viewpoint,
                                   const ClassExtent& extent,
                                   std::vector<std::uint8_t>& rejected,
                                   SizeFilterWorkspace& ws) {
    const auto clusters = static_cast<std::size_t>(std::max(num_clusters, 0));
    if (clusters < 2 || std::isinf(extent.diagonal_m)) return 0;
    ws.cluster_min_range_m.assign(clusters, std::numeric_limits<float>::infinity());
    ws.cluster_points.assign(clusters, 0U);
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (labels[i] < 0) continue;
        const auto c = static_cast<std::size_t>(labels[i]);
        const Eigen::Vector3f d = points[i] - viewpoint;
        ws.cluster_min_range_m[c] =
            std::min(ws.cluster_min_range_m[c], std::sqrt(d.x() * d.x() + d.y() * d.y()));
        ++ws.cluster_points[c];
    }
    // The reference: the largest cluster the size filter kept (ties: the lower label), the
    // mask's object as dbscan_keep: largest reads it. A nearer small cluster (a noisy mask's
    // touch on something in front) must not shadow the object's own pieces behind it.
    std::size_t ref = clusters;
    for (std::size_t c = 0; c < clusters; ++c)
        if (rejected[c] == 0 && (ref == clusters || ws.cluster_points[c] > ws.cluster_points[ref]))
            ref = c;
    if (ref == clusters) return 0;
    std::size_t count = 0;
    for (std::size_t c = 0; c < clusters; ++c) {
        if (rejected[c] != 0 ||
            !(ws.cluster_min_range_m[c] - ws.cluster_min_range_m[ref] > extent.diagonal_m))
            continue;
        rejected[c] = 1;
        ++count;
    }
    return count;
}

std::int32_t split_clusters_wider_than(std::span<const Eigen::Vector3f> points,
                                       std::span<std::int32_t> labels,
                                       std::int32_t num_clusters,
                                       double link_m,
                                       SizeFilterWorkspace& ws) {
    const std::size_t n = points.size();
    if (num_clusters <= 0 || n > kMaxSplitPoints || !std::isfinite(link_m)) return num_clusters;
    ws.parent.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        ws.parent[i] = static_cast<std::uint32_t>(i);
    const float link2 = static_cast<float>(link_m * link_m);
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] < 0) continue;
        for (std::size_t j = i + 1; j < n; ++j) {
            if (labels[j] != labels[i] || (points[i] - points[j]).squaredNorm() > link2) continue;
            core::link_roots(ws.parent, core::find_root(ws.parent, static_cast<std::uint32_t>(i)),
                             core::find_root(ws.parent, static_cast<std::uint32_t>(j)));
        }
    }
    ws.relabel.assign(n, -1);
    std::int32_t next = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] < 0) continue;
        const std::uint32_t r = core::find_root(ws.parent, static_cast<std::uint32_t>(i));
        if (ws.relabel[r] < 0) ws.relabel[r] = next++;
        labels[i] = ws.relabel[r];
    }
    return next;
}

}  // namespace zopp::lift
