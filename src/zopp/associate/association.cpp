// SPDX-License-Identifier: MIT
#include "zopp/associate/association.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <tuple>
#include <utility>

#include <tbb/parallel_for.h>

#include "zopp/core/assignment.hpp"

namespace zopp::associate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Wraps into [0, 2 pi).
double wrap_positive(double a) {
    a = std::fmod(a, 2.0 * kPi);
    return a < 0.0 ? a + 2.0 * kPi : a;
}

// Wraps into (-pi, pi].
double wrap_signed(double a) {
    a = wrap_positive(a);
    return a > kPi ? a - 2.0 * kPi : a;
}

std::size_t shared_count(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
    std::size_t shared = 0;
    auto i = a.begin();
    auto j = b.begin();
    while (i != a.end() && j != b.end()) {
        if (*i < *j) {
            ++i;
        } else if (*j < *i) {
            ++j;
        } else {
            ++shared;
            ++i;
            ++j;
        }
    }
    return shared;
}

bool vehicle(core::ClassId c) {
    return c == core::ClassId::kCar || c == core::ClassId::kTruck || c == core::ClassId::kBus ||
           c == core::ClassId::kOtherVehicle;
}
bool two_wheeler(core::ClassId c) {
    return c == core::ClassId::kBicycle || c == core::ClassId::kMotorcycle ||
           c == core::ClassId::kBicyclist || c == core::ClassId::kMotorcyclist;
}

struct Cues {
    double appearance = 0.5;
    double location = 0.0;
    double overlap = -1.0;  // < 0: no 3D cue
};

double combine(const AssociationConfig& config, const Cues& cues) {
    double sum =
        config.appearance_weight * cues.appearance + config.location_weight * cues.location;
    double weight = config.appearance_weight + config.location_weight;
    if (config.method == Method::k3d && cues.overlap >= 0.0) {
        sum += config.overlap_weight * cues.overlap;
        weight += config.overlap_weight;
    }
    return weight > 0.0 ? sum / weight : 0.0;
}

// The 3D cue of two observations (of the same frame if same_frame, so point indices compare).
double overlap_cue(const AssociationConfig& config,
                   const Observation& a,
                   const Observation& b,
                   bool same_frame,
                   double distance_scale_m) {
    const auto min_points = static_cast<std::size_t>(std::max(1, config.min_points));
    if (a.points.size() < min_points || b.points.size() < min_points) return -1.0;
    double cue = 0.0;
    if (same_frame) {
        const double fraction = static_cast<double>(shared_count(a.points, b.points)) /
                                static_cast<double>(std::min(a.points.size(), b.points.size()));
        cue = std::min(1.0, fraction / std::max(1e-9, config.overlap_full));
    }
    const double distance = (a.median_world - b.median_world).norm();
    cue = std::max(cue, std::max(0.0, 1.0 - distance / std::max(1e-9, distance_scale_m)));
    return cue;
}

// Union-find over tracks, with member lists for the conflict check.
struct Groups {
    std::vector<std::size_t> parent;
    std::vector<std::vector<std::size_t>> members;

    explicit Groups(std::size_t n) : parent(n), members(n) {
        std::iota(parent.begin(), parent.end(), std::size_t{0});
        for (std::size_t i = 0; i < n; ++i)
            members[i] = {i};
    }
    std::size_t find(std::size_t i) {
        while (parent[i] != i) {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        return i;
    }
    void join(std::size_t a, std::size_t b) {  // roots; the smaller index stays the root
        if (b < a) std::swap(a, b);
        parent[b] = a;
        members[a].insert(members[a].end(), members[b].begin(), members[b].end());
        members[b].clear();
    }
};

// Two tracks of one camera seen in a common frame cannot be one object.
bool tracks_conflict(const TrackObservations& a, const TrackObservations& b) {
    if (a.camera != b.camera) return false;
    auto i = a.frames.begin();
    auto j = b.frames.begin();
    while (i != a.frames.end() && j != b.frames.end()) {
        if (i->frame < j->frame) {
            ++i;
        } else if (j->frame < i->frame) {
            ++j;
        } else {
            return true;
        }
    }
    return false;
}

}  // namespace

bool compatible_classes(core::ClassId a, core::ClassId b) {
    return a == b || (vehicle(a) && vehicle(b)) || (two_wheeler(a) && two_wheeler(b));
}

double appearance_similarity(std::span<const float> a, std::span<const float> b) {
    if (a.empty() || b.empty() || a.size() != b.size()) return 0.5;
    double dot = 0.0;
    double na = 0.0;
    double nb = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        dot += static_cast<double>(a[i]) * b[i];
        na += static_cast<double>(a[i]) * a[i];
        nb += static_cast<double>(b[i]) * b[i];
    }
    if (na <= 0.0 || nb <= 0.0) return 0.5;
    return std::max(0.0, dot / std::sqrt(na * nb));
}

double location_similarity(const Observation& a, const Observation& b, double scale_rad) {
    const double half_a = 0.5 * wrap_positive(a.azimuth_left_rad - a.azimuth_right_rad);
    const double half_b = 0.5 * wrap_positive(b.azimuth_left_rad - b.azimuth_right_rad);
    const double centre_a = a.azimuth_right_rad + half_a;
    const double centre_b = b.azimuth_right_rad + half_b;
    const double gap = std::max(0.0, std::abs(wrap_signed(centre_a - centre_b)) - half_a - half_b);
    return std::max(0.0, 1.0 - gap / std::max(1e-9, scale_rad));
}

namespace {

using Entry = std::pair<std::size_t, std::size_t>;  // (track, observation)

// Who is seen in which frame: (track, observation) per frame, and the highest camera index.
struct Sightings {
    std::vector<std::vector<Entry>> by_frame;
    std::size_t max_camera = 0;
};

Sightings sightings(std::span<const TrackObservations> tracks) {
    std::uint32_t last_frame = 0;
    Sightings out;
    for (const TrackObservations& t : tracks) {
        if (!t.frames.empty()) last_frame = std::max(last_frame, t.frames.back().frame);
        out.max_camera = std::max(out.max_camera, t.camera);
    }
    out.by_frame.resize(static_cast<std::size_t>(last_frame) + 1);
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        for (std::size_t k = 0; k < tracks[i].frames.size(); ++k)
            out.by_frame[tracks[i].frames[k].frame].emplace_back(i, k);
    }
    return out;
}

struct PairVote {
    std::size_t a = 0;
    std::size_t b = 0;
    bool matched = false;
    double similarity = 0.0;
};

// The similarity of two observations of one frame in two cameras (none: not a candidate).
std::optional<double> view_similarity(const AssociationConfig& config,
                                      const TrackObservations& ta,
                                      const Observation& oa,
                                      const TrackObservations& tb,
                                      const Observation& ob) {
    if (!compatible_classes(ta.class_id, tb.class_id)) return std::nullopt;
    Cues cues;
    cues.location = location_similarity(oa, ob, config.location_scale_rad);
    if (cues.location <= 0.0) return std::nullopt;  // far apart in the panorama
    cues.appearance = appearance_similarity(ta.embedding, tb.embedding);
    if (config.method == Method::k3d)
        cues.overlap = overlap_cue(config, oa, ob, true, config.distance_scale_m);
    return combine(config, cues);
}

// One frame and pair of cameras: the votes of every candidate pair, and the assignment of the
// tracks each camera sees (one object has at most one track per camera and frame, so a frame's
// matching is one-to-one).
void vote_camera_pair(const AssociationConfig& config,
                      std::span<const TrackObservations> tracks,
                      const std::vector<Entry>& here,
                      std::size_t ca,
                      std::size_t cb,
                      std::vector<PairVote>& votes) {
    std::vector<Entry> rows;
    std::vector<Entry> cols;
    for (const auto& entry : here) {
        if (tracks[entry.first].camera == ca) rows.push_back(entry);
        if (tracks[entry.first].camera == cb) cols.push_back(entry);
    }
    if (rows.empty() || cols.empty()) return;
    std::vector<double> weights(rows.size() * cols.size(), 0.0);
    const std::size_t first_vote = votes.size();
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const TrackObservations& ta = tracks[rows[r].first];
        const Observation& oa = ta.frames[rows[r].second];
        for (std::size_t c = 0; c < cols.size(); ++c) {
            const TrackObservations& tb = tracks[cols[c].first];
            const std::optional<double> s =
                view_similarity(config, ta, oa, tb, tb.frames[cols[c].second]);
            if (!s) continue;
            votes.push_back({rows[r].first, cols[c].first, false, *s});
            if (*s >= config.min_similarity) weights[r * cols.size() + c] = *s;
        }
    }
    for (const auto& [r, c] : core::max_weight_assignment(weights, rows.size(), cols.size())) {
        for (std::size_t v = first_vote; v < votes.size(); ++v) {
            if (votes[v].a == rows[r].first && votes[v].b == cols[c].first) votes[v].matched = true;
        }
    }
}

struct Edge {
    double strength;
    std::size_t a;
    std::size_t b;
};

// Step 1: per frame and pair of cameras, the votes; reduced in frame order (the same totals
// whatever the scheduling) into the pairs matched in enough of their common frames, strongest
// first.
std::vector<Edge> view_edges(const AssociationConfig& config,
                             std::span<const TrackObservations> tracks,
                             const Sightings& seen) {
    std::vector<std::vector<PairVote>> frame_votes(seen.by_frame.size());
    tbb::parallel_for(std::size_t{0}, seen.by_frame.size(), [&](std::size_t f) {
        for (std::size_t ca = 0; ca <= seen.max_camera; ++ca)
            for (std::size_t cb = ca + 1; cb <= seen.max_camera; ++cb)
                vote_camera_pair(config, tracks, seen.by_frame[f], ca, cb, frame_votes[f]);
    });
    struct PairTotal {
        std::size_t covisible = 0;
        std::size_t matched = 0;
        double similarity_sum = 0.0;
    };
    std::map<std::pair<std::size_t, std::size_t>, PairTotal> totals;
    for (const auto& votes : frame_votes) {
        for (const PairVote& v : votes) {
            PairTotal& t = totals[{v.a, v.b}];
            ++t.covisible;
            if (v.matched) {
                ++t.matched;
                t.similarity_sum += v.similarity;
            }
        }
    }
    std::vector<Edge> edges;
    for (const auto& [pair, t] : totals) {
        if (t.matched == 0) continue;
        if (static_cast<double>(t.matched) <
            config.min_vote_fraction * static_cast<double>(t.covisible))
            continue;
        edges.push_back({t.similarity_sum, pair.first, pair.second});
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        return std::tie(y.strength, x.a, x.b) < std::tie(x.strength, y.a, y.b);
    });
    return edges;
}

bool groups_conflict(Groups& groups,
                     std::span<const TrackObservations> tracks,
                     std::size_t ra,
                     std::size_t rb) {
    for (const std::size_t x : groups.members[ra])
        for (const std::size_t y : groups.members[rb])
            if (tracks_conflict(tracks[x], tracks[y])) return true;
    return false;
}

// Step 2: join the strongest pairs first, never two tracks of one camera at the same time.
void join_views(const std::vector<Edge>& edges,
                std::span<const TrackObservations> tracks,
                Groups& groups,
                AssociationResult& result) {
    for (const Edge& e : edges) {
        const std::size_t ra = groups.find(e.a);
        const std::size_t rb = groups.find(e.b);
        if (ra == rb) continue;
        if (groups_conflict(groups, tracks, ra, rb)) {
            ++result.rejected_links;
            continue;
        }
        groups.join(ra, rb);
        ++result.view_links;
    }
}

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

// Step 4: global ids by first appearance (frame, camera, id).
void assign_global_ids(std::span<const TrackObservations> tracks,
                       Groups& groups,
                       AssociationResult& result) {
    using First = std::tuple<std::uint32_t, std::size_t, std::uint16_t, std::size_t>;
    std::vector<First> firsts;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        if (groups.find(i) != i) continue;
        First best{UINT32_MAX, 0, 0, i};
        for (const std::size_t m : groups.members[i]) {
            const TrackObservations& t = tracks[m];
            const std::uint32_t f = t.frames.empty() ? UINT32_MAX : t.frames.front().frame;
            best = std::min(best, std::make_tuple(f, t.camera, t.id, i));
        }
        firsts.push_back(best);
    }
    std::sort(firsts.begin(), firsts.end());
    for (std::size_t k = 0; k < firsts.size(); ++k) {
        for (const std::size_t m : groups.members[std::get<3>(firsts[k])])
            result.global_ids[m] = static_cast<std::uint32_t>(k + 1);
    }
    result.num_objects = firsts.size();
}

}  // namespace

AssociationResult associate_tracks(const AssociationConfig& config,
                                   std::span<const TrackObservations> tracks) {
    AssociationResult result;
    result.global_ids.assign(tracks.size(), 0);
    if (tracks.empty()) return result;
    Groups groups(tracks.size());
    join_views(view_edges(config, tracks, sightings(tracks)), tracks, groups, result);
    join_across_time(config, tracks, groups, result);
    assign_global_ids(tracks, groups, result);
    return result;
}

}  // namespace zopp::associate
