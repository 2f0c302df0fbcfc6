// SPDX-License-Identifier: MIT
// Association and 2D mask quality (zopp eval --tasks assoc): predicted per-camera mask tracks
// against the ground-truth instance masks (whose pixel values are global object ids).
//
// Each predicted track is the ground-truth object it overlaps most (pixels summed over all its
// frames); a track over background only has no object and is left out of the purities.
// - object_purity: of the ground-truth objects that some track covers, the fraction whose tracks
//   (all cameras, all frames) carry one global id.
// - id_purity: of the global ids that cover an object, the fraction whose tracks cover one object.
// Per ground-truth instance (object, camera, frame), its match is the predicted mask with IoU
// >= 0.5 (unique when it exists):
// - mask_iou: mean IoU of matched instances (panoptic quality's SQ); recall: matched / instances;
//   small_recall: the same for instances under 32 px tall.
// - class_confusion: of the tracks whose object's class has similar classes (truck / bus /
//   other_vehicle, bicycle / motorcycle, bicyclist / motorcyclist), the fraction labelled with
//   another class; class_accuracy over all tracks with an object.
// - id_switches: per (camera, object), changes of the matched track id between matched frames;
//   long_tracks: (camera, object) pairs matched in at least 20 frames, long_tracks_switched those
//   with a switch.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "zopp/core/image.hpp"
#include "zopp/core/mask_tracks.hpp"
#include "zopp/core/taxonomy.hpp"

namespace zopp::eval {

inline constexpr int kSmallObjectHeightPx = 32;
inline constexpr std::size_t kLongTrackFrames = 20;

/// What one camera frame contributes.
struct AssocFrameStats {
    struct Instance {
        std::uint32_t object = 0;
        int height_px = 0;
        std::uint16_t matched_track = 0;  ///< 0: no prediction with IoU >= 0.5
        double iou = 0.0;
    };
    std::vector<Instance> instances;  ///< sorted by object
    /// (track, object, shared pixels), object 0 = background.
    struct Overlap {
        std::uint16_t track = 0;
        std::uint32_t object = 0;
        std::uint64_t pixels = 0;
    };
    std::vector<Overlap> overlaps;
};

/// Compares one camera frame's masks (same size, else std::invalid_argument).
[[nodiscard]] AssocFrameStats assoc_frame_stats(const core::Image16& gt, const core::Image16& pred);

struct AssociationMetrics {
    double object_purity = 0.0;
    double id_purity = 0.0;
    double mask_iou = 0.0;
    double recall = 0.0;
    double small_recall = 0.0;
    double class_confusion = 0.0;
    double class_accuracy = 0.0;
    std::size_t objects = 0;        ///< ground-truth objects covered by a track
    std::size_t global_ids = 0;     ///< global ids covering an object
    std::size_t instances = 0;      ///< ground-truth (object, camera, frame) instances
    std::size_t small_instances = 0;
    std::size_t tracks = 0;         ///< predicted tracks covering an object
    std::size_t confusable_tracks = 0;
    std::size_t id_switches = 0;
    std::size_t long_tracks = 0;
    std::size_t long_tracks_switched = 0;
};

/// frames[c][f]: the stats of camera c, frame f; tracks: the predicted table (global ids);
/// object_classes: (object id, class), sorted by id.
[[nodiscard]] AssociationMetrics association_metrics(
    const std::vector<std::vector<AssocFrameStats>>& frames,
    const core::MaskTrackTable& tracks,
    std::span<const std::pair<std::uint32_t, core::ClassId>> object_classes);

}  // namespace zopp::eval
