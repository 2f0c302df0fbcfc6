// SPDX-License-Identifier: MIT
#include "zopp/boxes/static_track.hpp"

#include <algorithm>

#include "zopp/boxes/extension.hpp"
#include "zopp/boxes/support_filter.hpp"
#include "zopp/boxes/trim.hpp"
#include "zopp/boxes/vertical.hpp"

namespace zopp::boxes::detail {

namespace {

// Classes with a shorter prior length skip the multi-frame support filter (pedestrians).
constexpr double kSupportMinLength_m = 1.5;
// An object is at most this times its class's mean size: the largest members of a class are
// about 1.3 times its mean (passenger cars 4.5 m, the longest saloons and SUVs 5.3-5.9 m; a box
// truck of 7 m against 10 m trucks is shorter, not longer), and the mean may be learned from the
// log's few objects, whose spread is too narrow to bound the class. A longer aggregate holds
// something else.
constexpr double kMaxSizeRatio = 1.5;

// The static box in its observed frames, at each frame's own bottom; the static extension
// (BoxesConfig::static_extend) adds it where a frame's returns fill it, once the frames' returns
// are read (extension.hpp).
void emit_static_boxes(const TrackPoints& track,
                       const core::Box3& box,
                       const StaticVertical& v,
                       const std::optional<core::AxisScores>& axis,
                       double score,
                       std::span<const FrameContext> frames,
                       const BoxesConfig& config,
                       TrackOut& out) {
    for (std::size_t j = 0; j < track.frames.size(); ++j) {
        const std::size_t fi = track.frames[j].frame;
        if (!v.grounded[j]) ++out.counts.no_ground_boxes;
        emit_world_box(out, box, frames[fi], fi, track.frames[j].points.size(), score);
        // z from the frame's own bottom: a pose's z error (nuScenes poses keep the road's
        // pitch at z = 0) moves the world box, not the object in the frame.
        out.track.boxes.back().box.center.z() = v.bottom_vehicle[j] + 0.5 * v.height;
        out.track.boxes.back().axis = axis;
    }
    plan_static_extension(track, box, score, config, out);
}

}  // namespace

std::vector<Eigen::Vector3d> initial_box_inliers(const std::vector<Eigen::Vector3d>& all,
                                                 const completion::SizePrior& prior,
                                                 const BoxesConfig& config,
                                                 Scratch& s) {
    std::vector<Eigen::Vector3d> inliers = all;
    if (all.size() < config.min_fit_points) return inliers;
    const std::size_t stride = std::max<std::size_t>(
        1, all.size() / std::max<std::size_t>(1, config.initial_fit_max_points));
    s.bev.clear();
    for (std::size_t i = 0; i < all.size(); i += stride)
        s.bev.push_back(all[i].head<2>());
    const Rect2 r = *fit_lshape(s.bev, config.lshape);
    std::vector<double> a, b, z;
    for (const Eigen::Vector3d& p : all) {
        const Eigen::Vector2d q = to_local(p.head<2>(), r.center, r.yaw_rad);
        a.push_back(q.x());
        b.push_back(q.y());
        z.push_back(p.z());
    }
    // Trimmed only where each end's trim is a handful of points (>= 5): below that the
    // extreme points are as likely a sparse face (the few returns of a car's side seen at
    // a grazing angle) as a stray return, and the per-frame largest cluster and the support
    // filter have already dropped the scattered ones. Gaps, not counts, decide (trim.hpp).
    const double t = static_cast<double>(all.size()) * config.outlier_trim_fraction >= 5.0
                         ? config.outlier_trim_fraction
                         : 0.0;
    const double g = config.outlier_gap_m, m = config.outlier_margin_m;
    TrimmedInterval ia = trimmed_interval(a, t, g, m), ib = trimmed_interval(b, t, g, m);
    const TrimmedInterval iz = trimmed_interval(z, t, g, m);
    // Longer or wider than the class can be: a neighbour is in the aggregate (trim.hpp).
    if (prior.valid()) {
        const double max_length = kMaxSizeRatio * prior.length_m;
        const double max_width = kMaxSizeRatio * prior.width_m;
        const bool a_long = ia.hi - ia.lo >= ib.hi - ib.lo;
        ia = split_oversized(a, ia, a_long ? max_length : max_width, g, m);
        ib = split_oversized(b, ib, a_long ? max_width : max_length, g, m);
    }
    const double a0 = ia.lo, a1 = ia.hi, b0 = ib.lo, b1 = ib.hi, z0 = iz.lo, z1 = iz.hi;
    // trimmed_interval sorted a, b, z: the points are tested against their projections again.
    inliers.clear();
    for (const Eigen::Vector3d& p : all) {
        const Eigen::Vector2d q = to_local(p.head<2>(), r.center, r.yaw_rad);
        if (q.x() >= a0 && q.x() <= a1 && q.y() >= b0 && q.y() <= b1 && p.z() >= z0 && p.z() <= z1)
            inliers.push_back(p);
    }
    if (inliers.empty()) inliers = all;
    return inliers;
}

void process_static(const TrackPoints& track,
                    std::span<const std::vector<Eigen::Vector3d>> world,
                    std::span<const FrameContext> frames,
                    const BoxesConfig& config,
                    const completion::PointCompleter& completer,
                    Scratch& s,
                    TrackOut& out) {
    std::vector<Eigen::Vector3d> all;
    std::vector<Eigen::Vector2d> views;
    std::size_t best_frame = 0, best_count = 0;
    for (std::size_t j = 0; j < track.frames.size(); ++j) {
        all.insert(all.end(), world[j].begin(), world[j].end());
        const FrameContext& f = frames[track.frames[j].frame];
        views.push_back((f.T_world_vehicle * f.sensor_vehicle).head<2>());
        if (world[j].size() > best_count) {
            best_count = world[j].size();
            best_frame = j;
        }
    }
    // Only for objects of some length: a pedestrian is a handful of voxels, where the sparse
    // returns of a frame or two are the object itself (measured: docs/boxes.md).
    const completion::SizePrior prior = config.priors[static_cast<std::size_t>(track.class_id)];
    if (prior.valid() && prior.length_m >= kSupportMinLength_m)
        supported_points(world, config, all, out.counts, s);
    // Initial box on a stride subsample, with trimmed extents: outliers fall outside it.
    const std::vector<Eigen::Vector3d> inliers = initial_box_inliers(all, prior, config, s);
    // The road's direction near the object: the ego's heading in the frame that saw it best.
    const double road_axis = frames[track.frames[best_frame].frame].T_world_vehicle.yaw_rad();
    Fit fit =
        fit_object(inliers, views, track.class_id, std::nullopt, config, completer, s, road_axis);
    count_fit(fit, out.counts);
    apply_fallback_size(fit, track.class_id, config);
    const StaticVertical v = static_vertical(track, frames, fit, config, out.counts);
    core::Box3 box;
    box.center = {fit.center.x(), fit.center.y(), v.bottom_world + 0.5 * v.height};
    box.size = {fit.length_m, fit.width_m, v.height};
    box.heading_rad =
        static_heading(fit.yaw_rad, fit.center, frames[track.frames[best_frame].frame]);
    const double score = score_of(all.size(), track.frames.size(), config);
    emit_static_boxes(track, box, v, fit.axis, score, frames, config, out);
}

}  // namespace zopp::boxes::detail
