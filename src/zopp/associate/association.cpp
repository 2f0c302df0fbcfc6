// SPDX-License-Identifier: MIT
#include "zopp/associate/association.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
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
    double sum = config.appearance_weight * cues.appearance + config.location_weight * cues.location;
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

AssociationResult associate_tracks(const AssociationConfig& config,
                                   std::span<const TrackObservations> tracks) {
    const std::size_t n = tracks.size();
    AssociationResult result;
    result.global_ids.assign(n, 0);
    if (n == 0) return result;

    // Who is seen in which frame: (track, observation) per frame.
    std::uint32_t last_frame = 0;
    std::size_t max_camera = 0;
    for (const TrackObservations& t : tracks) {
        if (!t.frames.empty()) last_frame = std::max(last_frame, t.frames.back().frame);
        max_camera = std::max(max_camera, t.camera);
    }
    const std::size_t num_frames = static_cast<std::size_t>(last_frame) + 1;
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> seen(num_frames);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < tracks[i].frames.size(); ++k)
            seen[tracks[i].frames[k].frame].emplace_back(i, k);
    }

    // 1. Per frame and pair of cameras, the assignment of the tracks each camera sees (one
    // object has at most one track per camera and frame, so a frame's matching is one-to-one).
    struct PairVote {
        std::size_t a = 0;
        std::size_t b = 0;
        bool matched = false;
        double similarity = 0.0;
    };
    std::vector<std::vector<PairVote>> frame_votes(num_frames);
    const double distance_scale = config.distance_scale_m;
    tbb::parallel_for(std::size_t{0}, num_frames, [&](std::size_t f) {
        const auto& here = seen[f];
        std::vector<PairVote>& votes = frame_votes[f];
        for (std::size_t ca = 0; ca <= max_camera; ++ca) {
            for (std::size_t cb = ca + 1; cb <= max_camera; ++cb) {
                std::vector<std::pair<std::size_t, std::size_t>> rows;
                std::vector<std::pair<std::size_t, std::size_t>> cols;
                for (const auto& entry : here) {
                    if (tracks[entry.first].camera == ca) rows.push_back(entry);
                    if (tracks[entry.first].camera == cb) cols.push_back(entry);
                }
                if (rows.empty() || cols.empty()) continue;
                std::vector<double> weights(rows.size() * cols.size(), 0.0);
                const std::size_t first_vote = votes.size();
                for (std::size_t r = 0; r < rows.size(); ++r) {
                    const TrackObservations& ta = tracks[rows[r].first];
                    const Observation& oa = ta.frames[rows[r].second];
                    for (std::size_t c = 0; c < cols.size(); ++c) {
                        const TrackObservations& tb = tracks[cols[c].first];
                        if (!compatible_classes(ta.class_id, tb.class_id)) continue;
                        const Observation& ob = tb.frames[cols[c].second];
                        Cues cues;
                        cues.location = location_similarity(oa, ob, config.location_scale_rad);
                        if (cues.location <= 0.0) continue;  // far apart in the panorama
                        cues.appearance = appearance_similarity(ta.embedding, tb.embedding);
                        if (config.method == Method::k3d)
                            cues.overlap = overlap_cue(config, oa, ob, true, distance_scale);
                        const double s = combine(config, cues);
                        votes.push_back({rows[r].first, cols[c].first, false, s});
                        if (s >= config.min_similarity) weights[r * cols.size() + c] = s;
                    }
                }
                for (const auto& [r, c] : core::max_weight_assignment(weights, rows.size(), cols.size())) {
                    for (std::size_t v = first_vote; v < votes.size(); ++v) {
                        if (votes[v].a == rows[r].first && votes[v].b == cols[c].first)
                            votes[v].matched = true;
                    }
                }
            }
        }
    });
    // Reduced in frame order: the same totals whatever the scheduling.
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
    struct Edge {
        double strength;
        std::size_t a;
        std::size_t b;
    };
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

    // 2. Join the strongest pairs first, never two tracks of one camera at the same time.
    Groups groups(n);
    auto groups_conflict = [&](std::size_t ra, std::size_t rb) {
        for (const std::size_t x : groups.members[ra])
            for (const std::size_t y : groups.members[rb])
                if (tracks_conflict(tracks[x], tracks[y])) return true;
        return false;
    };
    for (const Edge& e : edges) {
        const std::size_t ra = groups.find(e.a);
        const std::size_t rb = groups.find(e.b);
        if (ra == rb) continue;
        if (groups_conflict(ra, rb)) {
            ++result.rejected_links;
            continue;
        }
        groups.join(ra, rb);
        ++result.view_links;
    }

    // 3. Across time: groups that end, linked to groups that start shortly after (one
    // assignment over all ends and starts).
    std::vector<std::size_t> roots;
    for (std::size_t i = 0; i < n; ++i)
        if (groups.find(i) == i && !tracks[i].frames.empty()) roots.push_back(i);
    struct GroupSummary {
        std::uint32_t first = 0;
        std::uint32_t last = 0;
        std::vector<const Observation*> first_obs;
        std::vector<const Observation*> last_obs;
        std::vector<float> embedding;
        core::ClassId class_id = core::ClassId::kUnlabeled;
    };
    std::vector<GroupSummary> summary(roots.size());
    for (std::size_t g = 0; g < roots.size(); ++g) {
        GroupSummary& s = summary[g];
        s.first = UINT32_MAX;
        std::size_t longest = 0;
        std::vector<double> sum;
        for (const std::size_t m : groups.members[roots[g]]) {
            const TrackObservations& t = tracks[m];
            if (t.frames.empty()) continue;
            s.first = std::min(s.first, t.frames.front().frame);
            s.last = std::max(s.last, t.frames.back().frame);
            if (t.frames.size() > longest) {
                longest = t.frames.size();
                s.class_id = t.class_id;
            }
            if (!t.embedding.empty()) {
                if (sum.empty()) sum.assign(t.embedding.size(), 0.0);
                if (sum.size() == t.embedding.size()) {
                    for (std::size_t i = 0; i < sum.size(); ++i)
                        sum[i] += static_cast<double>(t.embedding[i]) * static_cast<double>(t.frames.size());
                }
            }
        }
        for (const std::size_t m : groups.members[roots[g]]) {
            for (const Observation& o : tracks[m].frames) {
                if (o.frame == s.first) s.first_obs.push_back(&o);
                if (o.frame == s.last) s.last_obs.push_back(&o);
            }
        }
        s.embedding.assign(sum.begin(), sum.end());
    }
    const std::size_t ng = roots.size();
    std::vector<double> link_weights(ng * ng, 0.0);
    tbb::parallel_for(std::size_t{0}, ng, [&](std::size_t ga) {
        const GroupSummary& a = summary[ga];
        for (std::size_t gb = 0; gb < ng; ++gb) {
            const GroupSummary& b = summary[gb];
            if (ga == gb || b.first <= a.last) continue;
            const std::uint32_t gap = b.first - a.last;
            if (gap > static_cast<std::uint32_t>(std::max(0, config.max_gap_frames))) continue;
            if (!compatible_classes(a.class_id, b.class_id)) continue;
            Cues cues;
            cues.appearance = appearance_similarity(a.embedding, b.embedding);
            const double scale = config.location_scale_rad + config.link_scale_per_frame_rad * gap;
            const double dist_scale = config.distance_scale_m +
                                      config.max_speed_mps * gap / std::max(1e-9, config.frame_rate_hz);
            for (const Observation* oa : a.last_obs) {
                for (const Observation* ob : b.first_obs) {
                    cues.location = std::max(cues.location, location_similarity(*oa, *ob, scale));
                    if (config.method == Method::k3d)
                        cues.overlap = std::max(cues.overlap, overlap_cue(config, *oa, *ob, false, dist_scale));
                }
            }
            if (cues.location <= 0.0) continue;
            const double s = combine(config, cues);
            if (s >= config.link_min_similarity) link_weights[ga * ng + gb] = s;
        }
    });
    for (const auto& [ga, gb] : core::max_weight_assignment(link_weights, ng, ng)) {
        const std::size_t ra = groups.find(roots[ga]);
        const std::size_t rb = groups.find(roots[gb]);
        if (ra == rb || groups_conflict(ra, rb)) continue;
        groups.join(ra, rb);
        ++result.temporal_links;
    }

    // 4. Global ids by first appearance (frame, camera, id).
    std::vector<std::tuple<std::uint32_t, std::size_t, std::uint16_t, std::size_t>> firsts;
    for (std::size_t i = 0; i < n; ++i) {
        if (groups.find(i) != i) continue;
        std::tuple<std::uint32_t, std::size_t, std::uint16_t, std::size_t> best{UINT32_MAX, 0, 0, i};
        for (const std::size_t m : groups.members[i]) {
            const TrackObservations& t = tracks[m];
            const std::uint32_t f = t.frames.empty() ? UINT32_MAX : t.frames.front().frame;
            best = std::min(best, std::make_tuple(f, t.camera, t.id, i));
        }
        firsts.push_back(best);
    }
    std::sort(firsts.begin(), firsts.end());
    for (std::size_t k = 0; k < firsts.size(); ++k) {
        const std::size_t root = std::get<3>(firsts[k]);
        for (const std::size_t m : groups.members[root])
            result.global_ids[m] = static_cast<std::uint32_t>(k + 1);
    }
    result.num_objects = firsts.size();
    return result;
}

}  // namespace zopp::associate
