// SPDX-License-Identifier: MIT
#include "zopp/boxes/track_assembly.hpp"

#include <utility>

namespace zopp::boxes {

FrameInstances group_instances(std::span<const core::PointXYZI> cloud,
                               std::span<const core::PointLabel> labels) {
    FrameInstances d;
    for (std::size_t k = 0; k < cloud.size(); ++k) {
        const core::PointLabel& l = labels[k];
        if (l.instance_id == 0) continue;
        const core::PointXYZI& p = cloud[k];
        d.objects[l.instance_id].emplace_back(p.x, p.y, p.z);
        auto [it, inserted] = d.votes.try_emplace(l.instance_id);
        if (inserted) it->second.fill(0);
        ++it->second[l.class_id];
        ++d.labeled_points;
    }
    return d;
}

core::ClassId track_class(const ClassVotes& v) {
    std::size_t best = 0, best_votes = 0;
    for (std::size_t c = 0; c < core::kNumClasses; ++c) {
        if (!core::is_thing(static_cast<core::ClassId>(c))) continue;
        if (v[c] > best_votes) {
            best_votes = v[c];
            best = c;
        }
    }
    if (best_votes == 0) return core::ClassId::kUnlabeled;
    // A rider and its bicycle or motorcycle share one instance (Waymo's cyclist box): the
    // track is the rider's whenever riders make a tenth of its thing points.
    std::size_t thing_votes = 0;
    for (std::size_t c = 0; c < core::kNumClasses; ++c)
        if (core::is_thing(static_cast<core::ClassId>(c))) thing_votes += v[c];
    const std::size_t cyclist = v[static_cast<std::size_t>(core::ClassId::kBicyclist)];
    const std::size_t motorcyclist = v[static_cast<std::size_t>(core::ClassId::kMotorcyclist)];
    if (10 * (cyclist + motorcyclist) >= thing_votes) {
        best = static_cast<std::size_t>(cyclist >= motorcyclist ? core::ClassId::kBicyclist
                                                                : core::ClassId::kMotorcyclist);
    }
    return static_cast<core::ClassId>(best);
}

AssembledTracks assemble_tracks(std::span<FrameInstances> frames) {
    std::map<std::uint32_t, TrackPoints> by_id;
    std::map<std::uint32_t, ClassVotes> votes;
    AssembledTracks r;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        for (auto& [id, points] : frames[i].objects) {
            TrackPoints& t = by_id[id];
            t.id = id;
            t.frames.push_back({i, std::move(points)});
        }
        for (const auto& [id, v] : frames[i].votes) {
            auto [it, inserted] = votes.try_emplace(id);
            if (inserted) it->second.fill(0);
            for (std::size_t c = 0; c < core::kNumClasses; ++c)
                it->second[c] += v[c];
        }
        r.object_points += frames[i].labeled_points;
        frames[i] = {};
    }
    for (auto& [id, t] : by_id) {
        const core::ClassId c = track_class(votes.at(id));
        if (c == core::ClassId::kUnlabeled) {
            ++r.stuff_instances;  // an instance id on stuff points only: no box
            continue;
        }
        t.class_id = c;
        r.tracks.push_back(std::move(t));
    }
    return r;
}

}  // namespace zopp::boxes
