// SPDX-License-Identifier: MIT
#include "zopp/associate/time_links.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <map>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>

#include "zopp/associate/cues.hpp"
#include "zopp/core/assignment.hpp"

namespace zopp::associate::detail {
namespace {

struct GroupSummary {
    std::uint32_t first = 0;
    std::uint32_t last = 0;
    std::vector<const Observation*> first_obs;
    std::vector<const Observation*> last_obs;
    std::vector<float> embedding;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    // 3D: where the group is at its first and last frame, and its velocity there (world frame,
    // per frame), from the medians of its LiDAR points.
    bool has_start_3d = false;
    bool has_end_3d = false;
    Eigen::Vector3d start_world = Eigen::Vector3d::Zero();
    Eigen::Vector3d end_world = Eigen::Vector3d::Zero();
    Eigen::Vector3d end_velocity = Eigen::Vector3d::Zero();
};

// The group's span, class (its longest track's), frame-weighted mean embedding, and the
// observations at its first and last frames.
void summarize_members(std::span<const TrackObservations> tracks,
                       const std::vector<std::size_t>& members,
                       GroupSummary& s) {
    s.first = UINT32_MAX;
    std::size_t longest = 0;
    std::vector<double> sum;
    for (const std::size_t m : members) {
        const TrackObservations& t = tracks[m];
        if (t.frames.empty()) continue;
        s.first = std::min(s.first, t.frames.front().frame);
        s.last = std::max(s.last, t.frames.back().frame);
        if (t.frames.size() > longest) {
            longest = t.frames.size();
            s.class_id = t.class_id;
        }
        if (t.embedding.empty()) continue;
        if (sum.empty()) sum.assign(t.embedding.size(), 0.0);
        if (sum.size() != t.embedding.size()) continue;
        for (std::size_t i = 0; i < sum.size(); ++i)
            sum[i] += static_cast<double>(t.embedding[i]) * static_cast<double>(t.frames.size());
    }
    for (const std::size_t m : members) {
        for (const Observation& o : tracks[m].frames) {
            if (o.frame == s.first) s.first_obs.push_back(&o);
            if (o.frame == s.last) s.last_obs.push_back(&o);
        }
    }
    s.embedding.assign(sum.begin(), sum.end());
}

// 3D: per frame, the mean of the members' point medians (members with enough points); from
// them the group's start, end and velocity at the end (over up to 5 frames before it).
void locate_members(const AssociationConfig& config,
                    std::span<const TrackObservations> tracks,
                    const std::vector<std::size_t>& members,
                    GroupSummary& s) {
    std::map<std::uint32_t, std::pair<Eigen::Vector3d, int>> positions;
    const auto min_points = static_cast<std::size_t>(std::max(1, config.min_points));
    for (const std::size_t m : members) {
        for (const Observation& o : tracks[m].frames) {
            if (o.points.size() < min_points) continue;
            auto& [p, count] =
                positions.try_emplace(o.frame, Eigen::Vector3d::Zero(), 0).first->second;
            p += o.median_world;
            ++count;
        }
    }
    if (positions.empty()) return;
    s.has_start_3d = positions.begin()->first <= s.first + 2;
    s.start_world = positions.begin()->second.first / positions.begin()->second.second;
    const auto last = std::prev(positions.end());
    s.has_end_3d = last->first + 2 >= s.last;
    s.end_world = last->second.first / last->second.second;
    auto earlier = positions.lower_bound(last->first >= 5 ? last->first - 5 : 0);
    if (earlier != last) {  // 0 for a single position
        const Eigen::Vector3d p0 = earlier->second.first / earlier->second.second;
        s.end_velocity = (s.end_world - p0) / static_cast<double>(last->first - earlier->first);
        s.end_velocity.z() = 0.0;
    }
    if (s.has_end_3d) s.end_world += s.end_velocity * static_cast<double>(s.last - last->first);
}

// The similarity of linking group b (starting later) to group a (ending before); 0: no link.
double link_similarity(const AssociationConfig& config,
                       const GroupSummary& a,
                       const GroupSummary& b) {
    if (b.first <= a.last) return 0.0;
    const std::uint32_t gap = b.first - a.last;
    if (gap > static_cast<std::uint32_t>(std::max(0, config.max_gap_frames))) return 0.0;
    if (!compatible_classes(a.class_id, b.class_id)) return 0.0;
    Cues cues;
    cues.appearance = appearance_similarity(a.embedding, b.embedding);
    const double scale = config.location_scale_rad + config.link_scale_per_frame_rad * gap;
    for (const Observation* oa : a.last_obs) {
        for (const Observation* ob : b.first_obs)
            cues.location = std::max(cues.location, location_similarity(*oa, *ob, scale));
    }
    if (config.method == Method::k3d && a.has_end_3d && b.has_start_3d) {
        // Constant velocity from the end of a to the start of b; the tolerance grows with the
        // gap (speed changes, the median moving over the object's visible part). Whichever of
        // standing still and keeping the velocity explains b better. Across time the 3D position
        // is the better location: the panoramic extent of a near object sweeps fast as it
        // passes the car.
        const Eigen::Vector3d predicted = a.end_world + a.end_velocity * static_cast<double>(gap);
        const double dt_s = gap / std::max(1e-9, config.frame_rate_hz);
        const double distance =
            std::min((predicted - b.start_world).norm(), (a.end_world - b.start_world).norm());
        const double tolerance = config.distance_scale_m + config.max_speed_mps * dt_s;
        cues.location = std::max(0.0, 1.0 - distance / tolerance);
        cues.overlap = -1.0;
    }
    if (cues.location <= 0.0) return 0.0;
    // The longer the gap, the surer the link must be.
    const double s = combine(config, cues);
    return s >= config.link_min_similarity + config.link_penalty_per_frame * gap ? s : 0.0;
}

}  // namespace

// Step 3: across time, groups that end linked to groups that start shortly after (one
// assignment over all ends and starts).
void join_across_time(const AssociationConfig& config,
                      std::span<const TrackObservations> tracks,
                      Groups& groups,
                      AssociationResult& result) {
    std::vector<std::size_t> roots;
    for (std::size_t i = 0; i < tracks.size(); ++i)
        if (groups.find(i) == i && !tracks[i].frames.empty()) roots.push_back(i);
    std::vector<GroupSummary> summary(roots.size());
    for (std::size_t g = 0; g < roots.size(); ++g) {
        summarize_members(tracks, groups.members[roots[g]], summary[g]);
        if (config.method == Method::k3d)
            locate_members(config, tracks, groups.members[roots[g]], summary[g]);
    }
    const std::size_t ng = roots.size();
    std::vector<double> link_weights(ng * ng, 0.0);
    tbb::parallel_for(std::size_t{0}, ng, [&](std::size_t ga) {
        for (std::size_t gb = 0; gb < ng; ++gb)
            if (ga != gb)
                link_weights[ga * ng + gb] = link_similarity(config, summary[ga], summary[gb]);
    });
    for (const auto& [ga, gb] : core::max_weight_assignment(link_weights, ng, ng)) {
        const std::size_t ra = groups.find(roots[ga]);
        const std::size_t rb = groups.find(roots[gb]);
        if (ra == rb || groups_conflict(groups, tracks, ra, rb)) continue;
        groups.join(ra, rb);
        ++result.temporal_links;
    }
}

}  // namespace zopp::associate::detail
