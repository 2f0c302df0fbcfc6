// SPDX-License-Identifier: MIT
#include "zopp/associate/view_links.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>

#include "zopp/associate/cues.hpp"
#include "zopp/core/assignment.hpp"

namespace zopp::associate::detail {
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

// Step 2: join the strongest pairs first, never two tracks of one camera at the same time.
void join_edges(const std::vector<Edge>& edges,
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

}  // namespace

void join_views(const AssociationConfig& config,
                std::span<const TrackObservations> tracks,
                Groups& groups,
                AssociationResult& result) {
    join_edges(view_edges(config, tracks, sightings(tracks)), tracks, groups, result);
}

}  // namespace zopp::associate::detail
