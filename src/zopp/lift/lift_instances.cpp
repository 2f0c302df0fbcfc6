// SPDX-License-Identifier: MIT
#include "zopp/lift/lift_instances.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "zopp/lift/class_extent.hpp"

namespace zopp::lift {
namespace {

// Instance points less than the clearance above the ground lose their instance label (they fall
// back to their stuff label). The ground model sees only the points outside every instance, so
// that a car's lowest returns are not taken for the road (ground_exclude_instances; false: all
// points, measured in docs/lift.md "Session 8"). Returns the number removed.
std::size_t remove_ground(std::span<const core::PointXYZI> points,
                          const LiftConfig& config,
                          LiftWorkspace::Buffers& ws) {
    const std::size_t n = points.size();
    ws.ground_exclude.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const bool object = config.ground_exclude_instances && ws.instance[i] != kNone;
        ws.ground_exclude[i] = object || ws.skip[i] != 0 ? 1 : 0;
    }
    const ground::GroundModel model =
        ground::build_ground_model(points, config.ground, ws.ground_exclude);
    if (model.empty()) return 0;
    std::size_t removed = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (ws.instance[i] == kNone) continue;
        const core::PointXYZI& p = points[i];
        if (model.height_above_ground_m(p.x, p.y, p.z) < config.ground_clearance_m) {
            ws.instance[i] = kNone;
            ++removed;
        }
    }
    return removed;
}

// The samples the k-distance of an instance is read from (neighbourhood.hpp): 256 keep the
// median's sampling error near 3 % (1 / sqrt(256) / 2) at 256 x n distance evaluations.
constexpr std::size_t kKnnSamples = 256;

// The clusters of one instance's points (cl.xyz) in cl.result: DBSCAN with the radius from the
// points' own spacing; an instance too small for a DBSCAN core is all noise, or, kept
// (dbscan_keep_small), one cluster that the split and the filters judge like any other. Where
// the radius exceeds the class's footprint diagonal the clusters are split at it.
void cluster_instance(const LiftConfig& config,
                      const ClassExtent& extent,
                      double mean_range_m,
                      LiftWorkspace::Buffers::Cluster& cl) {
    const bool sparse = config.dbscan_keep_small && cl.xyz.size() < config.dbscan.min_points;
    bool wide = sparse;
    if (sparse) {
        cl.result.labels.assign(cl.xyz.size(), 0);
        cl.result.num_clusters = 1;
    } else {
        DbscanConfig dbscan_config = config.dbscan;
        const double spacing_m =
            config.dbscan_eps_spacing > 0.0
                ? k_distance_quantile_m(cl.xyz, config.dbscan.min_points - 1,
                                        config.dbscan_eps_quantile, kKnnSamples, cl.knn)
                : 0.0;
        dbscan_config.eps_m = std::max({dbscan_config.eps_m, config.dbscan_eps_spacing * spacing_m,
                                        config.dbscan_eps_per_m * mean_range_m});
        dbscan(cl.xyz, dbscan_config, cl.result, cl.workspace);
        wide = dbscan_config.eps_m > extent.diagonal_m;
    }
    if (config.split_wide_clusters && wide) {
        cl.result.num_clusters = split_clusters_wider_than(
            cl.xyz, cl.result.labels, cl.result.num_clusters, extent.diagonal_m, cl.size);
    }
}

// DBSCAN of one instance's points (slots [begin, end) of ws.instance_points), then the size
// filter of its clusters (size_filter.hpp, seen from `viewpoint`); marks the points they drop in
// ws.dbscan_removed (1: DBSCAN, 2: the size filter).
void dbscan_instance(std::span<const core::PointXYZI> points,
                     const LiftConfig& config,
                     const Eigen::Vector3f& viewpoint,
                     std::uint32_t begin,
                     std::uint32_t end,
                     LiftWorkspace::Buffers& ws) {
    LiftWorkspace::Buffers::Cluster& cl = ws.cluster.local();
    cl.xyz.clear();
    double range_sum_m = 0.0;
    for (std::uint32_t s = begin; s < end; ++s) {
        const core::PointXYZI& p = points[ws.instance_points[s]];
        cl.xyz.emplace_back(p.x, p.y, p.z);
        range_sum_m += std::sqrt(static_cast<double>(p.x) * p.x +
                                 static_cast<double>(p.y) * p.y);  // hypot is slow
    }
    const ClassExtent extent =
        max_class_extent(static_cast<core::ClassId>(ws.instance_class[ws.instance_points[begin]]));
    cluster_instance(config, extent, range_sum_m / static_cast<double>(end - begin), cl);
    cl.rejected.assign(static_cast<std::size_t>(cl.result.num_clusters), 0U);
    if (config.size_filter) {
        (void)reject_oversized_clusters(cl.xyz, cl.result.labels, cl.result.num_clusters, viewpoint,
                                        extent, config.size_margin, cl.rejected, cl.size);
    }
    if (config.depth_gap_filter) {  // marks 2 in `rejected`: its points count as behind_removed
        cl.behind.assign(cl.rejected.begin(), cl.rejected.end());
        (void)reject_clusters_behind(cl.xyz, cl.result.labels, cl.result.num_clusters, viewpoint,
                                     extent, cl.rejected, cl.size);
        for (std::size_t c = 0; c < cl.rejected.size(); ++c)
            if (cl.rejected[c] != 0 && cl.behind[c] == 0) cl.rejected[c] = 2;
    }
    std::int32_t keep = kNone;  // kNone with kAll: every cluster
    if (config.dbscan_keep == ClusterKeep::kLargest) {
        cl.sizes.assign(static_cast<std::size_t>(cl.result.num_clusters), 0U);
        for (const std::int32_t label : cl.result.labels)
            if (label >= 0) ++cl.sizes[static_cast<std::size_t>(label)];
        std::uint32_t best = 0;
        for (std::size_t label = 0; label < cl.sizes.size(); ++label) {
            if (cl.rejected[label] == 0 && cl.sizes[label] > best) {
                best = cl.sizes[label];
                keep = static_cast<std::int32_t>(label);
            }
        }
    }
    for (std::uint32_t s = begin; s < end; ++s) {
        const std::int32_t label = cl.result.labels[s - begin];
        const bool kept = label >= 0 && (keep == kNone || label == keep);
        if (!kept) {
            ws.dbscan_removed[ws.instance_points[s]] = 1;
        } else if (const std::uint8_t r = cl.rejected[static_cast<std::size_t>(label)]; r != 0) {
            ws.dbscan_removed[ws.instance_points[s]] = r == 2 ? 3 : 2;
        }
    }
}

}  // namespace

// The ground under the masks, then DBSCAN and the size filter per instance, over the points of
// all cameras with that global id.
void filter_instances(std::span<const core::PointXYZI> points,
                      std::span<const LiftCamera> cameras,
                      const LiftConfig& config,
                      LiftCounts& counts,
                      LiftWorkspace::Buffers& ws) {
    if (config.ground_filter) counts.ground_removed = remove_ground(points, config, ws);
    const std::size_t num_instances = ws.instance_ids.size();
    bucket_by_key(ws.instance, num_instances, ws.instance_start, ws.instance_points);
    ws.dbscan_removed.assign(points.size(), 0U);
    if (!config.dbscan_filter) return;
    // The size filter's viewpoint: the cameras' mean centre (they sit within a metre or two of
    // each other on the roof; the masks are what the cameras see).
    Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
    for (const LiftCamera& camera : cameras)
        viewpoint += camera.sensor->T_vehicle_camera.translation().cast<float>();
    if (!cameras.empty()) viewpoint /= static_cast<float>(cameras.size());
    tbb::parallel_for(std::size_t{0}, num_instances, [&](std::size_t k) {
        const std::uint32_t begin = ws.instance_start[k];
        const std::uint32_t end = ws.instance_start[k + 1];
        if (begin == end) return;
        dbscan_instance(points, config, viewpoint, begin, end, ws);
    });
}

}  // namespace zopp::lift
