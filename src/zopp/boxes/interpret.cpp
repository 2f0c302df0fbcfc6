// SPDX-License-Identifier: MIT
// Box interpretation (paper 3.3.2), the driver: the per-frame cluster filter (clusters.cpp), the
// log's own size priors (learned_priors.cpp), then per track its motion state (motion.cpp) and
// the static (static_track.cpp) or the dynamic path (dynamic_track.cpp); then the extensions
// into the frames without the track's labels (extension.cpp), as the frames' returns arrive.
#include "zopp/boxes/interpret.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "zopp/boxes/clusters.hpp"
#include "zopp/boxes/dynamic_track.hpp"
#include "zopp/boxes/extension.hpp"
#include "zopp/boxes/static_track.hpp"
#include "zopp/boxes/track_out.hpp"

namespace zopp::boxes {

namespace {

using detail::TrackOut;

// One track: its motion state, then the static or the dynamic path.
void interpret_track(const TrackPoints& kept,
                     std::span<const FrameContext> frames,
                     const BoxesConfig& config,
                     const completion::PointCompleter& completer,
                     TrackOut& out) {
    out.track.id = kept.id;
    out.track.class_id = kept.class_id;
    if (kept.frames.empty()) return;
    detail::Scratch s;
    std::vector<std::vector<Eigen::Vector3d>> world(kept.frames.size());
    for (std::size_t j = 0; j < kept.frames.size(); ++j) {
        const core::SE3& T = frames[kept.frames[j].frame].T_world_vehicle;
        world[j].reserve(kept.frames[j].points.size());
        for (const Eigen::Vector3d& p : kept.frames[j].points)
            world[j].push_back(T * p);
    }
    const completion::SizePrior prior = config.priors[static_cast<std::size_t>(kept.class_id)];
    const double view_slide_m = prior.valid() ? 0.5 * prior.length_m : 1.0;
    const MotionEstimate motion = classify_motion(world, view_slide_m, config.motion);
    out.track.motion = motion.state;
    out.counts.tracks = 1;
    out.counts.single_frame_tracks = motion.single_frame ? 1 : 0;
    if (motion.state == core::MotionState::kStatic) {
        out.counts.static_tracks = 1;
        detail::process_static(kept, world, frames, config, completer, s, out);
    } else {
        out.counts.dynamic_tracks = 1;
        detail::process_dynamic(kept, motion, world, frames, config, completer, s, out);
    }
}

// The counts of a track that got boxes (the outlier points are counted for every track).
void add_counts(const BoxesCounts& d, BoxesCounts& c) {
    c.tracks += d.tracks;
    c.static_tracks += d.static_tracks;
    c.dynamic_tracks += d.dynamic_tracks;
    c.boxes += d.boxes;
    c.single_frame_tracks += d.single_frame_tracks;
    c.few_point_fits += d.few_point_fits;
    c.collinear_fits += d.collinear_fits;
    c.no_ground_boxes += d.no_ground_boxes;
    c.smoothing_outliers += d.smoothing_outliers;
    c.completed_fits += d.completed_fits;
    c.heading_without_motion += d.heading_without_motion;
    c.unsupported_points += d.unsupported_points;
    c.extended_boxes += d.extended_boxes;
    c.clipped_top_fits += d.clipped_top_fits;
    c.axis_from_view += d.axis_from_view;
}

}  // namespace

BoxesInterpretation::BoxesInterpretation(std::span<const TrackPoints> tracks,
                                         std::span<const FrameContext> frames,
                                         const BoxesConfig& config,
                                         const completion::PointCompleter& completer)
    : BoxesInterpretation(
          std::vector<TrackPoints>(tracks.begin(), tracks.end()), frames, config, completer) {}

BoxesInterpretation::BoxesInterpretation(std::vector<TrackPoints>&& tracks,
                                         std::span<const FrameContext> frames,
                                         const BoxesConfig& config,
                                         const completion::PointCompleter& completer)
    : frames_(frames), config_(config), outs_(tracks.size()) {
    // Each track's points freed once clustered: one copy of the points is held, not two.
    std::vector<TrackPoints> kept(tracks.size());
    tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t t) {
        kept[t] = detail::clustered(tracks[t], frames, config, outs_[t].counts);
        tracks[t] = TrackPoints();
    });
    tracks = std::vector<TrackPoints>();
    interpret(std::move(kept), completer);
}

void BoxesInterpretation::interpret(std::vector<TrackPoints> kept,
                                    const completion::PointCompleter& completer) {
    // The log's own size priors (learned_priors.hpp), the table where it has too few objects.
    priors_ = learn_size_priors(kept, frames_, config_.priors, config_.learning);
    for (std::size_t c = 0; c < core::kNumClasses; ++c)
        if (config_.priors[c].valid()) config_.priors[c] = priors_[c].prior;
    tbb::parallel_for(std::size_t{0}, kept.size(), [&](std::size_t t) {
        interpret_track(kept[t], frames_, config_, completer, outs_[t]);
    });
}

BoxesInterpretation::~BoxesInterpretation() = default;

bool BoxesInterpretation::needs_returns() const {
    return std::any_of(outs_.begin(), outs_.end(), [](const TrackOut& o) {
        return o.extension.kind != detail::ExtensionPlan::Kind::kNone;
    });
}

void BoxesInterpretation::add_returns(std::size_t frame, ObstacleIndex returns) {
    if (frame != next_frame_ || frame >= frames_.size())
        throw std::logic_error("boxes: returns of frame " + std::to_string(frame) +
                               " added out of order (expected frame " +
                               std::to_string(next_frame_) + ")");
    held_.push_back(std::move(returns));
    ++next_frame_;
    max_held_ = std::max(max_held_, held_.size());
    if (next_frame_ - extended_to_ < kBlockFrames && next_frame_ < frames_.size()) return;
    std::vector<const ObstacleIndex*> window;
    for (const ObstacleIndex& r : held_)
        window.push_back(&r);
    extend(window, held_first_, next_frame_);
    // Kept for the next block: the frames its backward chains may reach.
    const std::size_t keep = std::min(held_.size(), detail::extension_window_frames(config_));
    held_.erase(held_.begin(), held_.end() - static_cast<std::ptrdiff_t>(keep));
    held_first_ = next_frame_ - keep;
}

void BoxesInterpretation::extend(std::span<const ObstacleIndex* const> window,
                                 std::size_t window_first,
                                 std::size_t last) {
    const detail::ReturnsWindow w{window_first, window};
    tbb::parallel_for(std::size_t{0}, outs_.size(), [&](std::size_t t) {
        if (outs_[t].extension.kind == detail::ExtensionPlan::Kind::kNone) return;
        detail::Scratch s;
        detail::extend_into(frames_, w, extended_to_, last, config_, s, outs_[t]);
    });
    extended_to_ = last;
}

BoxesResult BoxesInterpretation::finish() {
    if (next_frame_ != 0 && next_frame_ != frames_.size())
        throw std::logic_error("boxes: returns of " + std::to_string(next_frame_) + " of " +
                               std::to_string(frames_.size()) + " frames added");
    BoxesResult result;
    for (TrackOut& o : outs_) {
        result.counts.outlier_points += o.counts.outlier_points;
        if (o.track.boxes.empty()) continue;
        detail::sort_boxes(o);
        o.counts.boxes = o.track.boxes.size();
        add_counts(o.counts, result.counts);
        result.tracks.push_back(std::move(o.track));
    }
    result.priors = priors_;
    outs_.clear();
    return result;
}

BoxesResult interpret_boxes(std::span<const TrackPoints> tracks,
                            std::span<const FrameContext> frames,
                            const BoxesConfig& config,
                            const completion::PointCompleter& completer) {
    BoxesInterpretation b(tracks, frames, config, completer);
    // Every frame's index is at hand: one block over the whole sequence.
    if (b.needs_returns()) {
        std::vector<const ObstacleIndex*> window;
        for (const FrameContext& f : frames)
            window.push_back(&f.obstacles);
        b.extend(window, 0, frames.size());
        b.next_frame_ = frames.size();
    }
    return b.finish();
}

}  // namespace zopp::boxes
