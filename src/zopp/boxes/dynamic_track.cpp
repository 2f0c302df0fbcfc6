// SPDX-License-Identifier: MIT
#include "zopp/boxes/dynamic_track.hpp"

#include <algorithm>
#include <cmath>

#include "zopp/boxes/extension.hpp"
#include "zopp/boxes/smoothing.hpp"
#include "zopp/boxes/vertical.hpp"

namespace zopp::boxes::detail {

namespace {

// Frames without enough speed take the nearest moving frame's direction.
std::vector<std::optional<double>> fill_from_nearest(
    const std::vector<std::optional<double>>& travel) {
    const std::size_t n = travel.size();
    std::vector<std::optional<double>> filled(n);
    for (std::size_t j = 0; j < n; ++j) {
        for (std::size_t d = 0; d < n && !filled[j]; ++d) {
            if (j >= d && travel[j - d])
                filled[j] = travel[j - d];
            else if (j + d < n && travel[j + d])
                filled[j] = travel[j + d];
        }
    }
    return filled;
}

// The per-frame fits (vehicle frame, the long axis following the motion) and the track's
// anchor size: the anchor_quantile of the full fits' sizes, the prior where none is full.
struct InitialFits {
    std::vector<Fit> fits;
    Fit anchor;
};
InitialFits initial_fits(const TrackPoints& track,
                         const TravelDirections& travel,
                         std::span<const FrameContext> frames,
                         const BoxesConfig& config,
                         const completion::PointCompleter& completer,
                         Scratch& s,
                         TrackOut& out) {
    const std::size_t n = track.frames.size();
    InitialFits r;
    r.fits.resize(n);
    std::vector<double> lengths, widths;
    for (std::size_t j = 0; j < n; ++j) {
        const FrameContext& f = frames[track.frames[j].frame];
        const double ego_yaw = f.T_world_vehicle.yaw_rad();
        std::optional<double> hint, second_hint;
        if (travel.direction[j]) hint = *travel.direction[j] - ego_yaw;
        if (travel.direction_icp[j]) second_hint = *travel.direction_icp[j] - ego_yaw;
        const Eigen::Vector2d view = f.sensor_vehicle.head<2>();
        r.fits[j] = fit_object(track.frames[j].points, std::span(&view, 1), track.class_id, hint,
                               config, completer, s, std::nullopt, second_hint);
        count_fit(r.fits[j], out.counts);
        if (!r.fits[j].few_points && !r.fits[j].collinear) {
            lengths.push_back(r.fits[j].length_m);
            widths.push_back(r.fits[j].width_m);
        }
    }
    // Anchor: one size per track from the distribution of the initial boxes.
    r.anchor.length_m = quantile(lengths, config.anchor_quantile);
    r.anchor.width_m = quantile(widths, config.anchor_quantile);
    r.anchor.few_points = lengths.empty();
    apply_fallback_size(r.anchor, track.class_id, config);
    return r;
}

// Refit with the anchor: the box keeps the visible faces and extends away from the sensor.
// Per frame the world centre, the world yaw, the bottom (vehicle frame) and the view's height.
struct Refits {
    std::vector<Eigen::Vector2d> centers;
    std::vector<double> yaw_world, bottoms;
    std::vector<HeightInterval> views;
    std::vector<bool> has_ground;
};
Refits refit_with_anchor(const TrackPoints& track,
                         const InitialFits& initial,
                         std::span<const FrameContext> frames,
                         const BoxesConfig& config) {
    const std::size_t n = track.frames.size();
    const double prior_height_m = config.priors[static_cast<std::size_t>(track.class_id)].height_m;
    const Fit& anchor = initial.anchor;
    Refits r;
    r.centers.resize(n);
    r.yaw_world.resize(n);
    r.bottoms.resize(n);
    r.has_ground.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        const FrameContext& f = frames[track.frames[j].frame];
        const Fit& fit = initial.fits[j];
        const Eigen::Vector2d sensor =
            to_local(f.sensor_vehicle.head<2>(), fit.center, fit.yaw_rad);
        const Eigen::Vector2d local =
            body_centred(track.class_id)
                ? Eigen::Vector2d(0.5 * (fit.lo_x + fit.hi_x), 0.5 * (fit.lo_y + fit.hi_y))
                : Eigen::Vector2d(place_on_faces(fit.lo_x, fit.hi_x, sensor.x(), anchor.length_m),
                                  place_on_faces(fit.lo_y, fit.hi_y, sensor.y(), anchor.width_m));
        const Eigen::Vector2d c_v = from_local(local, fit.center, fit.yaw_rad);
        const Eigen::Vector3d c_w = f.T_world_vehicle * Eigen::Vector3d(c_v.x(), c_v.y(), 0.0);
        r.centers[j] = c_w.head<2>();
        r.yaw_world[j] = fit.yaw_rad + f.T_world_vehicle.yaw_rad();
        const GroundEvidence g = ground_near(f, c_v, track.frames[j].points, config);
        r.has_ground[j] = g.ground.has_value();
        r.bottoms[j] = box_bottom(fit.z_min, fit.z_max, g, prior_height_m, config);
        r.views.push_back(view_height(track.frames[j].points, r.bottoms[j], f, config));
    }
    return r;
}

}  // namespace

TravelDirections travel_directions(const TrackPoints& track,
                                   const MotionEstimate& motion,
                                   std::span<const std::vector<Eigen::Vector3d>> world,
                                   std::span<const double> times,
                                   const BoxesConfig& config) {
    const std::size_t n = track.frames.size();
    std::vector<Eigen::Vector2d> centroids(n);
    for (std::size_t j = 0; j < n; ++j) {
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const Eigen::Vector3d& p : world[j])
            c += p.head<2>();
        centroids[j] = c / static_cast<double>(std::max<std::size_t>(1, world[j].size()));
    }
    // Direction of travel per frame (world frame), from two estimates: the smoothed centroids,
    // and, for elongated objects, the motion estimate's ICP steps where the chain reaches the
    // frame. While the ego passes a truck, the centroid of its visible part slides sideways by
    // half its width (the direction swung by 30 degrees on the synth default drive) and the
    // aligned surfaces do not; but the ICP of two views of a near object that share little can
    // be the one that is off (10 degrees on the same truck). The fits keep their own
    // L-shape yaw unless it is far from both.
    const SmoothedTrajectory coarse = smooth_trajectory(times, centroids, config.smoothing);
    const bool elongated = elongated_class(config.priors[static_cast<std::size_t>(track.class_id)]);
    std::vector<std::optional<double>> travel_centroid(n), travel_icp(n);
    for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector2d& v = coarse.velocity_mps[j];
        if (v.norm() >= config.heading_min_speed_mps) travel_centroid[j] = std::atan2(v.y(), v.x());
        if (elongated && config.direction_from_icp && j < motion.step_m.size() &&
            motion.step_m[j].allFinite()) {
            const double dt = times[j] - times[motion.step_from_frame[j]];
            const Eigen::Vector2d w =
                dt > 0.0 ? Eigen::Vector2d(motion.step_m[j] / dt) : Eigen::Vector2d::Zero();
            if (w.norm() >= config.heading_min_speed_mps) travel_icp[j] = std::atan2(w.y(), w.x());
        }
    }
    TravelDirections t;
    t.direction = fill_from_nearest(travel_centroid);
    t.direction_icp = fill_from_nearest(travel_icp);
    for (std::size_t j = 0; j < n; ++j)
        if (!t.direction[j]) t.direction[j] = t.direction_icp[j];
    return t;
}

void process_dynamic(const TrackPoints& track,
                     const MotionEstimate& motion,
                     std::span<const std::vector<Eigen::Vector3d>> world,
                     std::span<const FrameContext> frames,
                     const BoxesConfig& config,
                     const completion::PointCompleter& completer,
                     Scratch& s,
                     TrackOut& out) {
    const std::size_t n = track.frames.size();
    std::vector<double> times(n);
    for (std::size_t j = 0; j < n; ++j)
        times[j] = frames[track.frames[j].frame].timestamp_s;
    const TravelDirections travel = travel_directions(track, motion, world, times, config);
    if (!travel.direction[0]) ++out.counts.heading_without_motion;
    const InitialFits initial = initial_fits(track, travel, frames, config, completer, s, out);
    const Fit& anchor = initial.anchor;
    const Refits refit = refit_with_anchor(track, initial, frames, config);
    const double height = object_height(refit.views, track.class_id, config, out.counts);
    const SmoothedTrajectory smooth = smooth_trajectory(times, refit.centers, config.smoothing);
    out.counts.smoothing_outliers += smooth.outliers_replaced;
    std::vector<core::Box3> world_boxes;  // per observed frame, for the extension
    // Near-square objects (pedestrians) take the heading of the motion; elongated ones the
    // L-shape yaw, its pi ambiguity resolved by the motion.
    const bool square = anchor.length_m < 1.3 * anchor.width_m;
    for (std::size_t j = 0; j < n; ++j) {
        const std::size_t fi = track.frames[j].frame;
        const FrameContext& f = frames[fi];
        const Eigen::Vector2d& v = smooth.velocity_mps[j];
        double heading = 0.0;
        if (travel.direction[j]) {
            const double moving_to = v.norm() >= config.heading_min_speed_mps
                                         ? std::atan2(v.y(), v.x())
                                         : *travel.direction[j];
            heading = (square || initial.fits[j].few_points)
                          ? core::wrap_angle_rad(moving_to)
                          : resolve_pi(refit.yaw_world[j], moving_to);
        } else {
            heading = static_heading(refit.yaw_world[j], smooth.position_m[j], f);
        }
        // z in the world frame: bottom from the frame's points and ground, the anchor height.
        const Eigen::Vector3d bottom_w =
            f.T_world_vehicle * Eigen::Vector3d(initial.fits[j].center.x(),
                                                initial.fits[j].center.y(), refit.bottoms[j]);
        core::Box3 box;
        box.center = {smooth.position_m[j].x(), smooth.position_m[j].y(),
                      bottom_w.z() + 0.5 * height};
        box.size = {anchor.length_m, anchor.width_m, height};
        box.heading_rad = heading;
        if (!refit.has_ground[j]) ++out.counts.no_ground_boxes;
        emit_world_box(out, box, f, fi, track.frames[j].points.size(),
                       score_of(track.frames[j].points.size(), n, config));
        out.track.boxes.back().axis = initial.fits[j].axis;
        world_boxes.push_back(box);
    }
    plan_dynamic_extension(track, smooth, world_boxes, frames, config, out);
}

}  // namespace zopp::boxes::detail
