// SPDX-License-Identifier: MIT
// The mask tracker of one camera (paper 3.1.1: SAM-Track's propagation between detections).
// SAM-Track re-detects every sam_gap frames and lets DeAOT carry the masks in between; zopp's
// tracker carries them with the segmenter itself: every live track re-prompts the decoder with
// its predicted box and its last mask; on a detection frame the detections are matched to the
// tracks by mask IoU plus an appearance term (mask-pooled encoder features), unmatched
// detections that lie mostly outside the tracked masks start tracks (SAM-Track's
// min_new_obj_iou), and a track with no pixels waits lost_frames frames before it ends.
//
// Everything is in the segmenter's mask grid (M x M cells over the model's S x S input), so the
// tracker never touches full-resolution images. The MaskTracker interface is what a learned
// video model (DeAOT, SAM 2, EfficientTAM) would implement instead.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "zopp/vision/detections.hpp"

namespace zopp::vision {

/// What the tracker asks of the segmenter for the current image of its camera.
class MaskPrompter {
  public:
    virtual ~MaskPrompter() = default;
    /// One M x M logit mask per box (grid units); previous[i] is the box's last mask (M x M
    /// logits) or nullptr.
    [[nodiscard]] virtual std::vector<std::vector<float>> decode(
        const std::vector<BoxF>& boxes, const std::vector<const std::vector<float>*>& previous) = 0;
    /// The appearance feature of a mask (M x M, 1 = inside), a unit vector (empty if none).
    [[nodiscard]] virtual std::vector<float> appearance(const std::vector<std::uint8_t>& mask) = 0;
};

/// SAM-Track's defaults where it has them (model_args.py segtracker_args).
struct TrackerConfig {
    int detect_every = 10;            ///< sam_gap: frames between detections (the first is one)
    double min_area_fraction = 8e-5;  ///< min_area 200 px of 1920 x 1280, as a fraction
    double min_new_fraction = 0.8;    ///< min_new_obj_iou: share of a new mask outside the tracks
    int max_tracks = 255;             ///< max_obj_num
    double match_iou = 0.3;           ///< a detection continues a track if their masks overlap so
    double appearance_weight = 0.3;   ///< similarity = (1 - w) IoU + w max(0, cosine)
    int lost_frames = 5;              ///< a track with no pixels is re-prompted this many frames
    double box_margin = 0.1;          ///< the re-prompt box grows by this fraction per side
    /// A track no detection confirms at this many detection frames in a row ends (a re-prompt
    /// that slid onto the background would otherwise live on); 0 = never.
    int unconfirmed_detections = 2;
};

/// One track's mask in the current frame.
struct TrackMask {
    std::uint16_t id = 0;
    int prompt = -1;
    std::vector<float> logits;  ///< M x M; the pixel belongs to the track of largest logit > 0
    BoxF box;                   ///< of the owned cells, grid units
};

/// A track as it is reported at the end (vision_tracks.json).
struct TrackRecord {
    std::uint16_t id = 0;
    int prompt = -1;
    float score = 0;               ///< its detections' best score
    std::vector<float> embedding;  ///< the mean of its frames' appearance features, unit length
    int frames = 0;                ///< frames with pixels
};

class MaskTracker {
  public:
    virtual ~MaskTracker() = default;
    /// One frame: detections (grid units) on a detection frame, nullptr otherwise. Returns the
    /// tracks with pixels in this frame, by id.
    [[nodiscard]] virtual std::vector<TrackMask> step(
        MaskPrompter& prompter, const std::vector<Detection2D>* detections) = 0;
    /// Every track that ever had pixels, by id.
    [[nodiscard]] virtual std::vector<TrackRecord> records() const = 0;
    /// Whether frame `frame` (0-based) is a detection frame.
    [[nodiscard]] virtual bool detects(std::size_t frame) const = 0;
};

/// The re-detect-and-propagate tracker above, on an M x M grid whose camera image covers
/// grid_width x grid_height cells (for the area threshold).
[[nodiscard]] std::unique_ptr<MaskTracker> make_mask_tracker(const TrackerConfig& config,
                                                             int mask_size,
                                                             double image_area_cells);

/// The cells of the largest logit > 0 among masks (index + 1, 0 = none), ties to the lower index.
[[nodiscard]] std::vector<std::uint16_t> owner_map(
    const std::vector<const std::vector<float>*>& masks, std::size_t cells);

}  // namespace zopp::vision
