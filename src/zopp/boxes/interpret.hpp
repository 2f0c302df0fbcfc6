// SPDX-License-Identifier: MIT
// Box interpretation (paper 3.3.2): per-point instances over a sequence -> tracked 3D boxes with
// a motion state.
//   static objects:  aggregate every frame's points in the world frame, L-shape fit an initial
//                    box (trimmed extents), drop the points outside it, farthest-point sample,
//                    complete, refit, transform the box back into every observed frame;
//   dynamic objects: per frame farthest-point sample, complete and fit an initial box; the long
//                    axis follows the motion; an anchor size per track from the distribution of
//                    the initial boxes; each frame refit with the anchor (pushed away from the
//                    sensor behind the visible faces); the centres smoothed in the world frame
//                    (linear fit + Kalman/RTS); heading resolved from the motion.
// Box bottoms snap to the local ground when the lowest point is near it (LiDAR rarely sees the
// bottom of a car); heights come from the points. Pure: no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/beams.hpp"
#include "zopp/boxes/learned_priors.hpp"
#include "zopp/boxes/lshape.hpp"
#include "zopp/boxes/motion.hpp"
#include "zopp/boxes/obstacles.hpp"
#include "zopp/boxes/smoothing.hpp"
#include "zopp/completion/completion.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/ground/ground_model.hpp"

namespace zopp::boxes {

struct BoxesConfig {
    LShapeConfig lshape;
    MotionConfig motion;
    SmoothingConfig smoothing;
    ground::GroundConfig ground;  ///< the ground model under the boxes (zopp::ground)
    BeamConfig beams;
    /// Where the ground under a box was not seen (ground.seen_radius_m), its bottom is the mean
    /// of the ground model's height, a normal prior with the model's spread (ground::PlaneSpread),
    /// truncated to the interval its lowest return and the beam below leave (box_bottom,
    /// vertical.hpp; docs/boxes.md, "Session 8: the bottom between the plane and the beams").
    bool bottom_beam_interval = true;
    /// Height of a body's lowest edge (sill, bumper) above the road: the beam below an object's
    /// lowest return may pass under it. Passenger cars 0.13-0.25 m, SUVs, vans and trucks up to
    /// about 0.3 m; the largest is taken, so that the floor (beam_floor.hpp) stays below the road.
    double body_clearance_m = 0.3;
    LearnedPriorConfig learning;
    std::size_t fps_points = 256;               ///< FPS sample size per fit (paper silent)
    std::size_t initial_fit_max_points = 4096;  ///< stride-subsample for the initial static fit
    /// Static aggregates: only points in voxels of this side seen in at least
    /// support_min_frames frames are kept (mask bleeding onto the road or a neighbour is
    /// sporadic, the object's own surface is seen again and again); 0 turns it off.
    double support_voxel_m = 0.25;
    std::size_t support_min_frames = 2;
    double outlier_trim_fraction = 0.01;  ///< initial static box: extents between these quantiles
    double outlier_margin_m = 0.1;        ///< points farther outside the initial box are dropped
    /// The quantile bounds move back out over points within this gap of the body (trim.hpp:
    /// a sparse far face is the object); 0: plain quantiles.
    double outlier_gap_m = 0.3;
    /// Per frame only the largest cluster of the track's points is kept (BEV cells of this size,
    /// 8-connected): scattered mislabelled returns are dropped.
    double cluster_gap_m = 1.0;
    /// ... and along the line of sight the cells grow to where successive beams land on a body
    /// whose profile rises at this angle to the ray, range x beam step / tan(angle)
    /// (clusters.hpp): a car's profile from its bumper's top to its roof rises 0.8-0.9 m over
    /// 2-2.5 m of boot and rear window (or bonnet and windscreen, or a pickup's bed), 20-25
    /// degrees; the lower end is taken. 0: square cells only.
    double cluster_face_angle_rad = 20.0 * std::numbers::pi / 180.0;
    /// ... but never beyond this fraction of the class's prior length: no ring passes over more
    /// of a body between two of its faces than its boot and rear window, or a pickup's bed, about
    /// half its length (docs/boxes.md, "Session 8"). 0: no cap.
    double cluster_hidden_fraction = 0.5;
    /// Static extension: a static track's box is also emitted in the frames where the track has
    /// no points (the 2D stage missed the object: far away, or hidden from the cameras) if the
    /// LiDAR has at least extend_min_points returns (0.1 m voxels) in the box higher than
    /// extend_clearance_m above its bottom. A static object does not move, so returns
    /// in its box are the object.
    bool static_extend = true;
    std::size_t extend_min_points = 5;
    double extend_clearance_m = 0.3;
    /// Both extensions count the returns within this of the box's footprint (its faces pass
    /// through the returns that made it).
    double extend_margin_m = 0.2;
    /// Dynamic elongated objects (vehicles) take their direction of travel from the motion
    /// estimate's ICP steps rather than from their centroids (process_dynamic says why).
    bool direction_from_icp = true;
    /// Dynamic extension: a dynamic track's box is carried on at its end velocity into up to
    /// this many frames before its first and after its last observation, and interpolated into
    /// the gaps between observations, each moved onto the LiDAR returns near it and kept where
    /// there are extend_min_points of them (0 turns it off); those boxes' scores are
    /// scaled by dynamic_extend_score (their positions come from predictions).
    std::size_t dynamic_extend_frames = 30;
    double dynamic_extend_score = 0.5;
    /// A dynamic track's observed box scores at least dynamic_extend_score x the score of the
    /// frame's returns in it, what an extension box on those returns would score (extension.cpp,
    /// raise_observed_score): observed frames never rank below interpolated ones.
    bool observed_score_floor = true;
    /// The dynamic extension looks for the object's returns this far around its predicted box.
    double dynamic_search_margin_m = 0.5;
    double anchor_quantile = 0.8;        ///< anchor size: this quantile of the initial sizes
    std::size_t min_fit_points = 4;      ///< fewer points: the size-prior fallback
    double min_size_m = 0.05;            ///< floor of every box dimension
    double ground_snap_m = 0.5;          ///< the bottom goes down to the ground if within this
    double heading_min_speed_mps = 1.0;  ///< slower: heading kept from the nearest moving frame
    /// A dynamic fit's yaw stays within this of the motion (15 degrees).
    double max_yaw_from_motion_rad = 15.0 * std::numbers::pi / 180.0;
    double score_points_scale = 20.0;  ///< score = (1 - e^(-points/this)) (1 - e^(-frames/..))
    double score_frames_scale = 3.0;
    /// Fallback sizes of few-point fits; the stage copies completion.priors here (one source).
    std::array<completion::SizePrior, core::kNumClasses> priors = completion::default_size_priors();
};

/// One frame's points of one track, in that frame's vehicle frame.
struct ObjectFrame {
    std::size_t frame = 0;
    std::vector<Eigen::Vector3d> points;
};

/// A track's points over the sequence (frames strictly increasing).
struct TrackPoints {
    std::uint32_t id = 0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    std::vector<ObjectFrame> frames;
};

/// What is known of a frame: the ego pose, the time, the LiDAR origin and the ground.
struct FrameContext {
    core::SE3 T_world_vehicle;
    double timestamp_s = 0.0;
    Eigen::Vector3d sensor_vehicle = Eigen::Vector3d::Zero();
    /// The local ground (zopp::ground, this frame's vehicle frame); may be empty: bottoms then
    /// come from the points only.
    ground::GroundModel ground;
    /// The frame's returns for the static extension; may be empty (no extension into it).
    ObstacleIndex obstacles;
    /// The rig's LiDARs and their beam elevations (estimated from the frame's returns): the
    /// next beam above an object's highest return bounds its top (beams.hpp). Empty or without
    /// elevations: heights come from the returns alone.
    std::vector<LidarBeams> lidars;
};

/// Counts for run.json; the degenerate cases are the documented fallbacks.
struct BoxesCounts {
    std::size_t tracks = 0;
    std::size_t static_tracks = 0;
    std::size_t dynamic_tracks = 0;
    std::size_t boxes = 0;
    std::size_t single_frame_tracks = 0;     ///< static by default
    std::size_t few_point_fits = 0;          ///< < min_fit_points: prior size around the centroid
    std::size_t collinear_fits = 0;          ///< a zero extent: floored / prior width
    std::size_t no_ground_boxes = 0;         ///< no ground near the box: bottom from the points
    std::size_t smoothing_outliers = 0;      ///< centres replaced by the linear fit
    std::size_t completed_fits = 0;          ///< fits where completion added points
    std::size_t heading_without_motion = 0;  ///< dynamic tracks that never moved fast enough
    std::size_t outlier_points = 0;          ///< dropped: outside the frame's largest cluster
    std::size_t unsupported_points = 0;      ///< static: dropped, seen in too few frames
    std::size_t extended_boxes = 0;    ///< boxes in frames without track points (both extensions)
    std::size_t clipped_top_fits = 0;  ///< no beam above the top: height from the prior, at least
    std::size_t axis_from_view = 0;    ///< length axis not the longer side (the view decided)
};

struct BoxesResult {
    std::vector<core::Track> tracks;  ///< in input order, boxes in each frame's vehicle frame
    BoxesCounts counts;
    LearnedPriors priors;  ///< the size priors used, per class (learned from the log or the table)
};

/// frames: indexed by frame number (every TrackPoints frame must be < frames.size()), each with
/// its obstacle index for the extensions. Deterministic and independent of the thread count.
[[nodiscard]] BoxesResult interpret_boxes(std::span<const TrackPoints> tracks,
                                          std::span<const FrameContext> frames,
                                          const BoxesConfig& config,
                                          const completion::PointCompleter& completer);

namespace detail {
struct TrackOut;
}

/// interpret_boxes in two passes over the frames, as the boxes stage runs it so that its memory
/// does not grow with the frames' returns (docs/batch.md). The constructor boxes every track in
/// its own frames (`frames`, whose obstacle indexes it does not read; the caller keeps them
/// alive until finish) and plans the extensions (BoxesConfig::static_extend,
/// dynamic_extend_frames); add_returns then takes each frame's returns in frame order and
/// extends the tracks into them, a block of kBlockFrames frames at a time, holding at most
/// dynamic_extend_frames + kBlockFrames frames' indexes (the chain before a track's first
/// observation runs backwards); finish returns what interpret_boxes returns for the same frames
/// with those indexes. Without any add_returns call, no box is extended (as with empty indexes).
class BoxesInterpretation {
  public:
    static constexpr std::size_t kBlockFrames = 16;
    BoxesInterpretation(std::span<const TrackPoints> tracks,
                        std::span<const FrameContext> frames,
                        const BoxesConfig& config,
                        const completion::PointCompleter& completer);
    /// The same, freeing each track's points once it has a copy of them (the boxes stage's).
    BoxesInterpretation(std::vector<TrackPoints>&& tracks,
                        std::span<const FrameContext> frames,
                        const BoxesConfig& config,
                        const completion::PointCompleter& completer);
    BoxesInterpretation(const BoxesInterpretation&) = delete;
    BoxesInterpretation& operator=(const BoxesInterpretation&) = delete;
    ~BoxesInterpretation();

    /// Whether any track has an extension to run (otherwise the returns need not be read).
    [[nodiscard]] bool needs_returns() const;
    /// Frame `frame`'s returns (vehicle frame; frames 0, 1, ... in turn; std::logic_error
    /// otherwise).
    void add_returns(std::size_t frame, ObstacleIndex returns);
    /// The boxes (every frame's returns added, or none). Call once.
    [[nodiscard]] BoxesResult finish();
    /// The most frames' obstacle indexes held at once so far.
    [[nodiscard]] std::size_t max_held_frames() const { return max_held_; }

  private:
    friend BoxesResult interpret_boxes(std::span<const TrackPoints>,
                                       std::span<const FrameContext>,
                                       const BoxesConfig&,
                                       const completion::PointCompleter&);
    void interpret(std::vector<TrackPoints> kept, const completion::PointCompleter& completer);
    void extend(std::span<const ObstacleIndex* const> window,
                std::size_t window_first,
                std::size_t last);
    std::span<const FrameContext> frames_;
    BoxesConfig config_;
    std::vector<detail::TrackOut> outs_;
    LearnedPriors priors_;
    std::vector<ObstacleIndex> held_;  // frames [held_first_, next_frame_)
    std::size_t held_first_ = 0;
    std::size_t next_frame_ = 0;   // the next frame add_returns takes
    std::size_t extended_to_ = 0;  // frames before this are extended into
    std::size_t max_held_ = 0;
};

}  // namespace zopp::boxes
