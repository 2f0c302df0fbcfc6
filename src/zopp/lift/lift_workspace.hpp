// SPDX-License-Identifier: MIT
// The buffers lift_points reuses from frame to frame (private to zopp::lift's sources), and the
// counting sort its steps share.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <tbb/enumerable_thread_specific.h>

#include "zopp/lift/dbscan.hpp"
#include "zopp/lift/lift.hpp"
#include "zopp/lift/neighbourhood.hpp"
#include "zopp/lift/parallax_filter.hpp"
#include "zopp/lift/projection.hpp"
#include "zopp/lift/size_filter.hpp"

namespace zopp::lift {

inline constexpr std::int32_t kNone = -1;

struct LiftWorkspace::Buffers {
    // Per camera.
    struct Camera {
        std::vector<std::vector<ProjectedPoint>> chunks;
        std::vector<ProjectedPoint> projected;
        std::vector<std::int32_t> id_track;     // mask id -> index into tracks, or kNone
        std::vector<std::int32_t> track;        // per projected point: index into tracks, or kNone
        std::vector<std::uint8_t> removed;      // per projected point: removed by the filter
        std::vector<std::uint32_t> mask_start;  // counting sort of projected points by track
        std::vector<std::uint32_t> by_mask;
        std::vector<std::pair<float, std::uint32_t>> mask_order;  // (median depth, track)
        std::vector<float> depths;
        std::vector<MaskPoint> mask_points;
        std::vector<std::uint8_t> mask_removed;
        std::vector<std::int32_t> track_instance;  // per track: dense instance index or kNone
        ParallaxWorkspace parallax;
        ParallaxFilterStats stats;
    };
    std::vector<Camera> cameras;
    std::vector<CameraProjector> projectors;
    // Per point.
    std::vector<std::uint8_t> skip;
    std::vector<std::uint8_t> seen;
    std::vector<std::uint8_t> parallax_removed;
    std::vector<std::int32_t> instance;  // dense instance index of the best thing label
    std::vector<float> instance_score;
    std::vector<std::uint8_t> instance_class;
    std::vector<std::uint8_t> stuff_class;
    // Instances.
    std::vector<std::uint32_t> instance_ids;  // dense index -> global id
    std::vector<std::uint32_t> instance_start;
    std::vector<std::uint32_t> instance_points;
    std::vector<std::uint8_t> dbscan_removed;  // 1: DBSCAN noise (or not the largest), 2: size,
                                               // 3: depth gap
    std::vector<std::uint8_t> ground_exclude;
    std::vector<std::uint8_t> has_points;  // per instance: some point keeps its label
    struct Cluster {
        std::vector<Eigen::Vector3f> xyz;
        std::vector<std::uint32_t> sizes;
        KDistanceWorkspace knn;
        std::vector<std::uint8_t> rejected;  // per cluster: 1 size filter, 2 depth-gap filter
        std::vector<std::uint8_t> behind;    // the size filter's verdicts before the depth gap
        SizeFilterWorkspace size;
        DbscanResult result;
        DbscanWorkspace workspace;
    };
    tbb::enumerable_thread_specific<Cluster> cluster;
};

// Counting sort of indices by key: members[start[k] .. start[k + 1]) are the indices i, in
// ascending order, with keys[i] == k; indices whose key is kNone are left out.
void bucket_by_key(std::span<const std::int32_t> keys,
                   std::size_t num_keys,
                   std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& members);

}  // namespace zopp::lift
