// SPDX-License-Identifier: MIT
#include "zopp/eval/association_metrics.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace zopp::eval {
namespace {

// Similar-class groups: the confusions a 2D model makes (0 = none).
int similar_group(core::ClassId c) {
    using core::ClassId;
    if (c == ClassId::kTruck || c == ClassId::kBus || c == ClassId::kOtherVehicle) return 1;
    if (c == ClassId::kBicycle || c == ClassId::kMotorcycle) return 2;
    if (c == ClassId::kBicyclist || c == ClassId::kMotorcyclist) return 3;
    return 0;
}

using ObjectClasses = std::span<const std::pair<std::uint32_t, core::ClassId>>;

core::ClassId class_of(ObjectClasses object_classes, std::uint32_t o) {
    const auto it = std::lower_bound(object_classes.begin(), object_classes.end(), o,
                                     [](const std::pair<std::uint32_t, core::ClassId>& a,
                                        std::uint32_t v) { return a.first < v; });
    return it != object_classes.end() && it->first == o ? it->second : core::ClassId::kUnlabeled;
}

// Pixels shared by each (camera, track) with each object, over all frames.
using SharedPixels =
    std::map<std::pair<std::size_t, std::uint16_t>, std::map<std::uint32_t, std::uint64_t>>;

// Instance recall, mask IoU and id switches per camera; the shared pixels on the way.
void score_instances(const std::vector<std::vector<AssocFrameStats>>& frames,
                     SharedPixels& shared,
                     AssociationMetrics& m) {
    double iou_sum = 0.0;
    std::size_t matched = 0;
    std::size_t small_matched = 0;
    for (std::size_t c = 0; c < frames.size(); ++c) {
        // Per object in this camera: the matched track ids in frame order.
        std::map<std::uint32_t, std::vector<std::uint16_t>> sequence;
        for (const AssocFrameStats& f : frames[c]) {
            for (const auto& o : f.overlaps)
                shared[{c, o.track}][o.object] += o.pixels;
            for (const auto& i : f.instances) {
                ++m.instances;
                const bool small = i.height_px < kSmallObjectHeightPx;
                if (small) ++m.small_instances;
                if (i.matched_track == 0) continue;
                ++matched;
                if (small) ++small_matched;
                iou_sum += i.iou;
                sequence[i.object].push_back(i.matched_track);
            }
        }
        for (const auto& [object, ids] : sequence) {
            std::size_t switches = 0;
            for (std::size_t k = 1; k < ids.size(); ++k)
                if (ids[k] != ids[k - 1]) ++switches;
            m.id_switches += switches;
            if (ids.size() >= kLongTrackFrames) {
                ++m.long_tracks;
                if (switches > 0) ++m.long_tracks_switched;
            }
        }
    }
    m.mask_iou = matched ? iou_sum / static_cast<double>(matched) : 0.0;
    m.recall = m.instances ? static_cast<double>(matched) / static_cast<double>(m.instances) : 0.0;
    m.small_recall = m.small_instances ? static_cast<double>(small_matched) /
                                             static_cast<double>(m.small_instances)
                                       : 0.0;
}

// Each track's object: the most shared pixels over all frames (ties: the lower object id);
// from them the purity of objects and global ids, and the class accuracy.
void score_tracks(const SharedPixels& shared,
                  const core::MaskTrackTable& tracks,
                  ObjectClasses object_classes,
                  AssociationMetrics& m) {
    std::map<std::uint32_t, std::set<std::uint32_t>> globals_of_object;
    std::map<std::uint32_t, std::set<std::uint32_t>> objects_of_global;
    std::size_t correct_class = 0;
    std::size_t confused = 0;
    for (const auto& [key, objects] : shared) {
        std::uint32_t best = 0;
        std::uint64_t best_pixels = 0;
        for (const auto& [o, pixels] : objects) {
            if (o != 0 && pixels > best_pixels) {
                best = o;
                best_pixels = pixels;
            }
        }
        if (best == 0) continue;
        const core::MaskTrack* track = tracks.find(key.first, key.second);
        if (!track) continue;
        ++m.tracks;
        globals_of_object[best].insert(track->global_id);
        objects_of_global[track->global_id].insert(best);
        const core::ClassId truth = class_of(object_classes, best);
        if (track->class_id == truth) ++correct_class;
        if (similar_group(truth) != 0) {
            ++m.confusable_tracks;
            if (track->class_id != truth) ++confused;
        }
    }
    m.objects = globals_of_object.size();
    std::size_t pure_objects = 0;
    for (const auto& [o, globals] : globals_of_object)
        if (globals.size() == 1 && *globals.begin() != 0) ++pure_objects;
    std::size_t pure_ids = 0;
    for (const auto& [g, objects] : objects_of_global) {
        if (g == 0) continue;  // unassociated tracks form no global id
        ++m.global_ids;
        if (objects.size() == 1) ++pure_ids;
    }
    m.object_purity =
        m.objects ? static_cast<double>(pure_objects) / static_cast<double>(m.objects) : 0.0;
    m.id_purity =
        m.global_ids ? static_cast<double>(pure_ids) / static_cast<double>(m.global_ids) : 0.0;
    m.class_accuracy =
        m.tracks ? static_cast<double>(correct_class) / static_cast<double>(m.tracks) : 0.0;
    m.class_confusion = m.confusable_tracks ? static_cast<double>(confused) /
                                                  static_cast<double>(m.confusable_tracks)
                                            : 0.0;
}

}  // namespace

AssocFrameStats assoc_frame_stats(const core::Image16& gt, const core::Image16& pred) {
    if (gt.width_px != pred.width_px || gt.height_px != pred.height_px ||
        gt.pixels.size() != pred.pixels.size()) {
        throw std::invalid_argument("assoc_frame_stats: masks differ in size");
    }
    std::map<std::pair<std::uint16_t, std::uint32_t>, std::uint64_t> overlap;
    std::map<std::uint32_t, std::pair<int, int>> rows;  // object -> (min, max) row
    std::map<std::uint32_t, std::uint64_t> gt_area;
    std::map<std::uint16_t, std::uint64_t> pred_area;
    const auto w = static_cast<std::size_t>(gt.width_px);
    for (std::size_t p = 0; p < gt.pixels.size(); ++p) {
        const std::uint32_t o = gt.pixels[p];
        const std::uint16_t t = pred.pixels[p];
        if (o != 0) {
            ++gt_area[o];
            const int y = static_cast<int>(p / w);
            auto [it, inserted] = rows.try_emplace(o, y, y);
            if (!inserted) it->second.second = y;
        }
        if (t != 0) {
            ++pred_area[t];
            ++overlap[{t, o}];
        }
    }
    AssocFrameStats stats;
    for (const auto& [key, pixels] : overlap)
        stats.overlaps.push_back({key.first, key.second, pixels});
    for (const auto& [o, area] : gt_area) {
        AssocFrameStats::Instance instance;
        instance.object = o;
        instance.height_px = rows[o].second - rows[o].first + 1;
        for (const auto& [key, pixels] : overlap) {
            if (key.second != o) continue;
            const double iou = static_cast<double>(pixels) /
                               static_cast<double>(area + pred_area[key.first] - pixels);
            if (iou >= 0.5 && iou > instance.iou) {
                instance.iou = iou;
                instance.matched_track = key.first;
            }
        }
        stats.instances.push_back(instance);
    }
    return stats;
}

AssociationMetrics association_metrics(
    const std::vector<std::vector<AssocFrameStats>>& frames,
    const core::MaskTrackTable& tracks,
    std::span<const std::pair<std::uint32_t, core::ClassId>> object_classes) {
    AssociationMetrics m;
    SharedPixels shared;
    score_instances(frames, shared, m);
    score_tracks(shared, tracks, object_classes, m);
    return m;
}

}  // namespace zopp::eval
