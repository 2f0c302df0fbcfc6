// SPDX-License-Identifier: MIT
// Box interpretation (paper 3.3.2), the driver: the per-frame cluster filter (clusters.cpp), the
// log's own size priors (learned_priors.cpp), then per track its motion state (motion.cpp) and
// the static (static_track.cpp) or the dynamic path (dynamic_track.cpp).
#include "zopp/boxes/interpret.hpp"

#include <tbb/parallel_for.h>

#include "zopp/boxes/clusters.hpp"
#include "zopp/boxes/dynamic_track.hpp"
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
    out.counts.boxes = out.track.boxes.size();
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

BoxesResult interpret_boxes(std::span<const TrackPoints> tracks,
                            std::span<const FrameContext> frames,
                            const BoxesConfig& config,
                            const completion::PointCompleter& completer) {
    std::vector<TrackOut> outs(tracks.size());
    std::vector<TrackPoints> kept(tracks.size());
    tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t t) {
        kept[t] = detail::clustered(tracks[t], frames, config, outs[t].counts);
    });
    // The log's own size priors (learned_priors.hpp), the table where it has too few objects.
    const LearnedPriors learned = learn_size_priors(kept, frames, config.priors, config.learning);
    BoxesConfig local = config;
    for (std::size_t c = 0; c < core::kNumClasses; ++c)
        if (config.priors[c].valid()) local.priors[c] = learned[c].prior;
    tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t t) {
        interpret_track(kept[t], frames, local, completer, outs[t]);
    });
    BoxesResult result;
    for (TrackOut& o : outs) {
        result.counts.outlier_points += o.counts.outlier_points;
        if (o.track.boxes.empty()) continue;
        add_counts(o.counts, result.counts);
        result.tracks.push_back(std::move(o.track));
    }
    result.priors = learned;
    return result;
}

}  // namespace zopp::boxes
