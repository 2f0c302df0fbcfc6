// SPDX-License-Identifier: MIT
// Multi-view SAM-Track association (paper section 3.1.2): per-camera tracks, whose ids mean
// nothing across cameras, get one global id per physical object across cameras and time.
//
// The paper's similarity of two tracks is the cosine of their appearance features plus a
// location similarity from the horizontal distance of the objects in the panorama of all cameras
// in panoramic order. zopp's panorama is the calibrated one: a mask's horizontal extent is the
// interval of vehicle-frame azimuths its columns look along (the images concatenated in
// panoramic order, with the overlap of neighbouring cameras removed), so the same object seen in
// two cameras lies at the same place. The 3D-aware method ("3d") adds the LiDAR points that
// project into each mask: the share of points two masks have in common, and the distance of
// their point sets' medians.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/taxonomy.hpp"

namespace zopp::associate {

/// One track in one frame.
struct Observation {
    std::uint32_t frame = 0;
    /// Horizontal extent in the panorama: vehicle-frame azimuths (counter-clockwise from +x) of
    /// the mask's leftmost and rightmost columns; left >= right, up to wrap-around at +-pi.
    double azimuth_left_rad = 0.0;
    double azimuth_right_rad = 0.0;
    /// 3D cue: indices (into the frame's LiDAR points, sorted, unique) of the points that project
    /// into the mask, and the per-axis median of their world coordinates (valid if any).
    std::vector<std::uint32_t> points;
    Eigen::Vector3d median_world = Eigen::Vector3d::Zero();
};

/// One camera's track over the sequence.
struct TrackObservations {
    std::size_t camera = 0;
    std::uint16_t id = 0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    std::vector<float> embedding;  ///< may be empty (appearance then counts as neutral, 0.5)
    std::vector<Observation> frames;  ///< sorted by frame, at most one per frame
};

enum class Method { kPaper, k3d };

struct AssociationConfig {
    Method method = Method::kPaper;
    // Similarity = weighted mean of the cues (weights need not sum to 1).
    double appearance_weight = 0.5;
    double location_weight = 0.5;
    double overlap_weight = 1.0;  ///< the 3D cue (method 3d only)
    /// Location similarity = max(0, 1 - gap / location_scale_rad), gap = the angle between the
    /// two masks' panoramic extents (0 where they overlap).
    double location_scale_rad = 0.08;
    /// 3D cue: shared points / points of the smaller mask, saturating at overlap_full; or, if
    /// higher, max(0, 1 - median distance / distance_scale_m).
    double overlap_full = 0.3;
    double distance_scale_m = 2.0;
    int min_points = 3;  ///< fewer points than this: no 3D cue (the paper's similarity alone)
    /// A pair of tracks seen in the same frame is matched in that frame by the assignment if its
    /// similarity reaches min_similarity; the tracks are joined if they are matched in at least
    /// min_vote_fraction of the frames where both are seen.
    double min_similarity = 0.55;
    double min_vote_fraction = 0.5;
    /// Across time: a group of tracks that ends is linked to one that starts at most
    /// max_gap_frames later (an id switch, an object passing between cameras) if their
    /// similarity reaches link_min_similarity; the location scale grows by
    /// link_scale_per_frame_rad per frame of gap (3d: the distance scale by max_speed_mps).
    int max_gap_frames = 10;
    double link_min_similarity = 0.6;
    double link_scale_per_frame_rad = 0.02;
    double max_speed_mps = 15.0;
    double frame_rate_hz = 10.0;
};

struct AssociationResult {
    /// Per input track (input order), its global id: 1, 2, ... by the first appearance of the
    /// object (frame, then camera, then id).
    std::vector<std::uint32_t> global_ids;
    std::size_t num_objects = 0;
    std::size_t view_links = 0;      ///< pairs joined by the per-frame multi-view assignment
    std::size_t temporal_links = 0;  ///< groups joined across time
    std::size_t rejected_links = 0;  ///< joins refused: two tracks of one camera at one time
};

/// Associates all tracks. Deterministic and independent of the thread count.
[[nodiscard]] AssociationResult associate_tracks(const AssociationConfig& config,
                                                 std::span<const TrackObservations> tracks);

/// Whether two classes can be one object: equal, or both vehicles (car, truck, bus,
/// other_vehicle), or both of bicycle / motorcycle / bicyclist / motorcyclist (a 2D model
/// confuses them).
[[nodiscard]] bool compatible_classes(core::ClassId a, core::ClassId b);

/// The similarity cues, exposed for tests: cosine of embeddings mapped to [0, 1] as
/// max(0, cos); location similarity of two panoramic extents.
[[nodiscard]] double appearance_similarity(std::span<const float> a, std::span<const float> b);
[[nodiscard]] double location_similarity(const Observation& a,
                                         const Observation& b,
                                         double scale_rad);

}  // namespace zopp::associate
