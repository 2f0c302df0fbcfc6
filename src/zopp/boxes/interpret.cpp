// SPDX-License-Identifier: MIT
#include "zopp/boxes/interpret.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <tbb/parallel_for.h>

#include "zopp/boxes/fps.hpp"
#include "zopp/core/angle.hpp"
#include "zopp/core/box.hpp"

namespace zopp::boxes {

namespace {

constexpr double kPi = std::numbers::pi;

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    q = std::clamp(q, 0.0, 1.0);
    const auto k =
        static_cast<std::ptrdiff_t>(std::lround(q * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[static_cast<std::size_t>(k)];
}

// Angle difference modulo `period`, in [0, period / 2].
double angle_gap(double a, double b, double period) {
    double d = std::fmod(std::abs(a - b), period);
    return std::min(d, period - d);
}

// The one of yaw + k pi closest to `direction`.
double resolve_pi(double yaw, double direction) {
    return angle_gap(yaw, direction, 2.0 * kPi) <= kPi / 2.0 ? core::wrap_angle_rad(yaw)
                                                             : core::wrap_angle_rad(yaw + kPi);
}

/// A fitted object in some frame F: footprint, vertical extent, long-axis yaw (mod pi).
struct Fit {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double length_m = 0.0;
    double width_m = 0.0;
    double yaw_rad = 0.0;  ///< direction of the long axis, mod pi
    double z_min = 0.0;
    double z_max = 0.0;
    /// Observed (not completed) extremes in the object frame (x along yaw): for anchoring.
    double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;
    bool few_points = false;
    bool collinear = false;
    bool completed = false;
};

struct Scratch {
    std::vector<double> fps;
    std::vector<Eigen::Vector3d> sampled;
    std::vector<Eigen::Vector2d> bev;
    std::vector<Eigen::Vector3d> local;
    std::vector<Eigen::Vector2d> views;
    std::vector<float> ground;
};

Eigen::Vector2d to_local(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    const Eigen::Vector2d d = p - c;
    return {cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y()};
}

Eigen::Vector2d from_local(const Eigen::Vector2d& q, const Eigen::Vector2d& c, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    return {c.x() + cs * q.x() - sn * q.y(), c.y() + sn * q.x() + cs * q.y()};
}

/// FPS, L-shape, long-axis choice, completion and the final extents of one point set.
/// long_axis_hint: a direction (rad) the long axis should follow (the motion), if known.
Fit fit_object(std::span<const Eigen::Vector3d> points,
               std::span<const Eigen::Vector2d> viewpoints,
               core::ClassId class_id,
               std::optional<double> long_axis_hint,
               const BoxesConfig& config,
               const completion::PointCompleter& completer,
               Scratch& s) {
    Fit fit;
    // 1. Farthest-point sample.
    const std::vector<std::size_t> idx = farthest_point_sampling(points, config.fps_points, s.fps);
    s.sampled.clear();
    s.bev.clear();
    fit.z_min = std::numeric_limits<double>::infinity();
    fit.z_max = -fit.z_min;
    for (const std::size_t i : idx) {
        s.sampled.push_back(points[i]);
        s.bev.push_back(points[i].head<2>());
    }
    for (const Eigen::Vector3d& p : points) {
        fit.z_min = std::min(fit.z_min, p.z());
        fit.z_max = std::max(fit.z_max, p.z());
    }
    // 2. L-shape (yaw modulo pi/2), or the few-point fallback.
    Rect2 rect;
    if (points.size() < config.min_fit_points) {
        fit.few_points = true;
        rect = rect_at_yaw(s.bev, long_axis_hint.value_or(0.0));
    } else {
        rect = *fit_lshape(s.bev, config.lshape);
    }
    // 3. Which axis is the length: the motion if known, else the larger extent.
    double yaw = rect.yaw_rad;
    if (long_axis_hint) {
        const double alt = rect.yaw_rad + kPi / 2.0;
        yaw =
            angle_gap(alt, *long_axis_hint, kPi) < angle_gap(yaw, *long_axis_hint, kPi) ? alt : yaw;
    } else if (rect.extent2_m > rect.extent1_m) {
        yaw = rect.yaw_rad + kPi / 2.0;
    }
    yaw = std::fmod(yaw, kPi);
    // A vehicle moves along its length: an L-shape yaw far from the motion (a truck's cab and
    // cargo box, a partial view) loses to the motion direction.
    if (long_axis_hint && !fit.few_points &&
        angle_gap(yaw, *long_axis_hint, kPi) > config.max_yaw_from_motion_rad) {
        yaw = std::fmod(*long_axis_hint + 2.0 * kPi, kPi);
        rect = rect_at_yaw(s.bev, yaw);
    }
    // 4. Object-aligned frame at the rectangle's centre; complete there.
    s.local.clear();
    for (const Eigen::Vector3d& p : s.sampled) {
        const Eigen::Vector2d q = to_local(p.head<2>(), rect.center, yaw);
        s.local.emplace_back(q.x(), q.y(), p.z());
    }
    s.views.clear();
    for (const Eigen::Vector2d& v : viewpoints)
        s.views.push_back(to_local(v, rect.center, yaw));
    fit.lo_x = fit.lo_y = std::numeric_limits<double>::infinity();
    fit.hi_x = fit.hi_y = -fit.lo_x;
    for (const Eigen::Vector3d& q : s.local) {
        fit.lo_x = std::min(fit.lo_x, q.x());
        fit.hi_x = std::max(fit.hi_x, q.x());
        fit.lo_y = std::min(fit.lo_y, q.y());
        fit.hi_y = std::max(fit.hi_y, q.y());
    }
    completion::CompletionResult done = completer.complete({class_id, s.local, s.views});
    fit.completed = done.completed_width || done.completed_length;
    double lo_x = fit.lo_x, hi_x = fit.hi_x, lo_y = fit.lo_y, hi_y = fit.hi_y;
    for (const Eigen::Vector3d& q : done.points) {
        lo_x = std::min(lo_x, q.x());
        hi_x = std::max(hi_x, q.x());
        lo_y = std::min(lo_y, q.y());
        hi_y = std::max(hi_y, q.y());
    }
    fit.length_m = hi_x - lo_x;
    fit.width_m = hi_y - lo_y;
    const Eigen::Vector2d mid(0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y));
    // Re-express the observed extremes relative to the new centre.
    fit.lo_x -= mid.x();
    fit.hi_x -= mid.x();
    fit.lo_y -= mid.y();
    fit.hi_y -= mid.y();
    fit.center = from_local(mid, rect.center, yaw);
    fit.yaw_rad = yaw;
    if (!fit.few_points && std::min(fit.length_m, fit.width_m) < 1e-3) fit.collinear = true;
    return fit;
}

/// Ground height (frame F = vehicle frame of `frame`) around a footprint, if any.
std::optional<double> ground_near(const FrameContext& frame,
                                  const Eigen::Vector2d& center_vehicle,
                                  double radius_m,
                                  Scratch& s) {
    return frame.ground.median_height(center_vehicle.x() - radius_m, center_vehicle.y() - radius_m,
                                      center_vehicle.x() + radius_m, center_vehicle.y() + radius_m,
                                      s.ground);
}

double box_bottom(double z_min, std::optional<double> ground, const BoxesConfig& config) {
    if (ground && z_min - *ground <= config.ground_snap_m) return std::min(z_min, *ground);
    return z_min;
}

double score_of(std::size_t points, std::size_t frames, const BoxesConfig& config) {
    const double a = 1.0 - std::exp(-static_cast<double>(points) / config.score_points_scale);
    const double b = 1.0 - std::exp(-static_cast<double>(frames) / config.score_frames_scale);
    return std::clamp(a * b, 0.01, 1.0);
}

/// Sizes floored, and a prior where the fit has nothing to say.
void apply_fallback_size(Fit& fit, core::ClassId class_id, const BoxesConfig& config) {
    const completion::SizePrior prior = config.priors[static_cast<std::size_t>(class_id)];
    if (fit.few_points && prior.valid()) {
        fit.length_m = std::max(fit.length_m, prior.length_m);
        fit.width_m = std::max(fit.width_m, prior.width_m);
    }
    fit.length_m = std::max(fit.length_m, config.min_size_m);
    fit.width_m = std::max(fit.width_m, config.min_size_m);
}

// The heading to give a static object (or a dynamic one that never moved): vehicles park along
// the street facing the traffic of their side; with right-hand traffic an object right of the
// ego's path faces the ego's way, one left of it faces the other way. Only APH depends on it.
double static_heading(double long_yaw_world,
                      const Eigen::Vector2d& center_world,
                      const FrameContext& frame) {
    const double ego_yaw = frame.T_world_vehicle.yaw_rad();
    const Eigen::Vector3d c_v =
        frame.T_world_vehicle.inverse() * Eigen::Vector3d(center_world.x(), center_world.y(), 0.0);
    const double facing = c_v.y() <= 0.0 ? ego_yaw : ego_yaw + kPi;
    return resolve_pi(long_yaw_world, facing);
}

struct TrackOut {
    core::Track track;
    BoxesCounts counts;
};

void emit_world_box(TrackOut& out,
                    const core::Box3& box_world,
                    const FrameContext& frame,
                    std::size_t frame_index,
                    std::size_t num_points,
                    double score) {
    core::TrackBox tb;
    tb.frame = frame_index;
    tb.box = core::transform_box(frame.T_world_vehicle.inverse(), box_world);
    tb.score = score;
    tb.num_points = static_cast<std::uint32_t>(num_points);
    out.track.boxes.push_back(tb);
}

void count_fit(const Fit& fit, BoxesCounts& c) {
    c.few_point_fits += fit.few_points ? 1 : 0;
    c.collinear_fits += fit.collinear ? 1 : 0;
    c.completed_fits += fit.completed ? 1 : 0;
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
    // Initial box on a stride subsample, with trimmed extents: outliers fall outside it.
    std::vector<Eigen::Vector3d> inliers = all;
    if (all.size() >= config.min_fit_points) {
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
        const double t = all.size() >= 20 ? config.outlier_trim_fraction : 0.0;
        const double m = config.outlier_margin_m;
        const double a0 = quantile(a, t) - m, a1 = quantile(a, 1.0 - t) + m;
        const double b0 = quantile(b, t) - m, b1 = quantile(b, 1.0 - t) + m;
        const double z0 = quantile(z, t) - m, z1 = quantile(z, 1.0 - t) + m;
        inliers.clear();
        for (std::size_t i = 0; i < all.size(); ++i) {
            if (a[i] >= a0 && a[i] <= a1 && b[i] >= b0 && b[i] <= b1 && z[i] >= z0 && z[i] <= z1)
                inliers.push_back(all[i]);
        }
        if (inliers.empty()) inliers = all;
    }
    Fit fit = fit_object(inliers, views, track.class_id, std::nullopt, config, completer, s);
    count_fit(fit, out.counts);
    apply_fallback_size(fit, track.class_id, config);
    // Ground: the median over the frames of the local ground, in world z.
    std::vector<double> grounds;
    const double radius = 0.5 * std::max(fit.length_m, fit.width_m) + config.ground_window_m;
    for (const ObjectFrame& of : track.frames) {
        const FrameContext& f = frames[of.frame];
        const Eigen::Vector3d c_v = f.T_world_vehicle.inverse() *
                                    Eigen::Vector3d(fit.center.x(), fit.center.y(), fit.z_min);
        if (const auto g = ground_near(f, c_v.head<2>(), radius, s))
            grounds.push_back((f.T_world_vehicle * Eigen::Vector3d(c_v.x(), c_v.y(), *g)).z());
    }
    std::optional<double> ground;
    if (!grounds.empty()) ground = quantile(grounds, 0.5);
    const double bottom = box_bottom(fit.z_min, ground, config);
    const double height = std::max(config.min_size_m, fit.z_max - bottom);
    core::Box3 box;
    box.center = {fit.center.x(), fit.center.y(), bottom + 0.5 * height};
    box.size = {fit.length_m, fit.width_m, height};
    box.heading_rad =
        static_heading(fit.yaw_rad, fit.center, frames[track.frames[best_frame].frame]);
    const double score = score_of(all.size(), track.frames.size(), config);
    for (std::size_t j = 0; j < track.frames.size(); ++j) {
        const std::size_t fi = track.frames[j].frame;
        if (!ground) ++out.counts.no_ground_boxes;
        emit_world_box(out, box, frames[fi], fi, track.frames[j].points.size(), score);
    }
}

void process_dynamic(const TrackPoints& track,
                     std::span<const std::vector<Eigen::Vector3d>> world,
                     std::span<const FrameContext> frames,
                     const BoxesConfig& config,
                     const completion::PointCompleter& completer,
                     Scratch& s,
                     TrackOut& out) {
    const std::size_t n = track.frames.size();
    std::vector<double> times(n);
    std::vector<Eigen::Vector2d> centroids(n);
    for (std::size_t j = 0; j < n; ++j) {
        times[j] = frames[track.frames[j].frame].timestamp_s;
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const Eigen::Vector3d& p : world[j])
            c += p.head<2>();
        centroids[j] = c / static_cast<double>(std::max<std::size_t>(1, world[j].size()));
    }
    // Direction of travel per frame from the smoothed centroids (world frame).
    const SmoothedTrajectory coarse = smooth_trajectory(times, centroids, config.smoothing);
    std::vector<std::optional<double>> travel(n);
    for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector2d& v = coarse.velocity_mps[j];
        if (v.norm() >= config.heading_min_speed_mps) travel[j] = std::atan2(v.y(), v.x());
    }
    // Frames without enough speed take the nearest moving frame's direction.
    std::vector<std::optional<double>> direction(n);
    for (std::size_t j = 0; j < n; ++j) {
        for (std::size_t d = 0; d < n && !direction[j]; ++d) {
            if (j >= d && travel[j - d])
                direction[j] = travel[j - d];
            else if (j + d < n && travel[j + d])
                direction[j] = travel[j + d];
        }
    }
    if (!direction[0]) ++out.counts.heading_without_motion;

    // Initial fits per frame, in the vehicle frame, the long axis following the motion.
    std::vector<Fit> fits(n);
    std::vector<double> lengths, widths, heights;
    for (std::size_t j = 0; j < n; ++j) {
        const FrameContext& f = frames[track.frames[j].frame];
        const double ego_yaw = f.T_world_vehicle.yaw_rad();
        std::optional<double> hint;
        if (direction[j]) hint = *direction[j] - ego_yaw;
        const Eigen::Vector2d view = f.sensor_vehicle.head<2>();
        fits[j] = fit_object(track.frames[j].points, std::span(&view, 1), track.class_id, hint,
                             config, completer, s);
        count_fit(fits[j], out.counts);
        if (!fits[j].few_points && !fits[j].collinear) {
            lengths.push_back(fits[j].length_m);
            widths.push_back(fits[j].width_m);
        }
    }
    // Anchor: one size per track from the distribution of the initial boxes.
    Fit anchor;
    anchor.length_m = quantile(lengths, config.anchor_quantile);
    anchor.width_m = quantile(widths, config.anchor_quantile);
    anchor.few_points = lengths.empty();
    apply_fallback_size(anchor, track.class_id, config);

    // Refit with the anchor: the box keeps the visible faces and extends away from the sensor.
    std::vector<Eigen::Vector2d> centers(n);
    std::vector<double> yaw_world(n), bottoms(n), tops(n);
    std::vector<bool> has_ground(n);
    for (std::size_t j = 0; j < n; ++j) {
        const FrameContext& f = frames[track.frames[j].frame];
        const Fit& fit = fits[j];
        const Eigen::Vector2d sensor =
            to_local(f.sensor_vehicle.head<2>(), fit.center, fit.yaw_rad);
        const auto place = [](double lo, double hi, double sensor_pos, double size) {
            if (hi - lo >= size || (sensor_pos >= lo && sensor_pos <= hi)) return 0.5 * (lo + hi);
            return sensor_pos < lo ? lo + 0.5 * size : hi - 0.5 * size;
        };
        const Eigen::Vector2d local(place(fit.lo_x, fit.hi_x, sensor.x(), anchor.length_m),
                                    place(fit.lo_y, fit.hi_y, sensor.y(), anchor.width_m));
        const Eigen::Vector2d c_v = from_local(local, fit.center, fit.yaw_rad);
        const Eigen::Vector3d c_w = f.T_world_vehicle * Eigen::Vector3d(c_v.x(), c_v.y(), 0.0);
        centers[j] = c_w.head<2>();
        yaw_world[j] = fit.yaw_rad + f.T_world_vehicle.yaw_rad();
        const double radius =
            0.5 * std::max(anchor.length_m, anchor.width_m) + config.ground_window_m;
        const std::optional<double> g = ground_near(f, c_v, radius, s);
        has_ground[j] = g.has_value();
        bottoms[j] = box_bottom(fit.z_min, g, config);
        tops[j] = fit.z_max;
        heights.push_back(fit.z_max - bottoms[j]);
    }
    const double height = std::max(config.min_size_m, quantile(heights, config.anchor_quantile));
    const SmoothedTrajectory smooth = smooth_trajectory(times, centers, config.smoothing);
    out.counts.smoothing_outliers += smooth.outliers_replaced;
    // Near-square objects (pedestrians) take the heading of the motion; elongated ones the
    // L-shape yaw, its pi ambiguity resolved by the motion.
    const bool square = anchor.length_m < 1.3 * anchor.width_m;
    for (std::size_t j = 0; j < n; ++j) {
        const std::size_t fi = track.frames[j].frame;
        const FrameContext& f = frames[fi];
        const Eigen::Vector2d& v = smooth.velocity_mps[j];
        double heading = 0.0;
        if (direction[j]) {
            const double motion =
                v.norm() >= config.heading_min_speed_mps ? std::atan2(v.y(), v.x()) : *direction[j];
            heading = (square || fits[j].few_points) ? core::wrap_angle_rad(motion)
                                                     : resolve_pi(yaw_world[j], motion);
        } else {
            heading = static_heading(yaw_world[j], smooth.position_m[j], f);
        }
        // z in the world frame: bottom from the frame's points and ground, the anchor height.
        const Eigen::Vector3d bottom_w =
            f.T_world_vehicle * Eigen::Vector3d(fits[j].center.x(), fits[j].center.y(), bottoms[j]);
        core::Box3 box;
        box.center = {smooth.position_m[j].x(), smooth.position_m[j].y(),
                      bottom_w.z() + 0.5 * height};
        box.size = {anchor.length_m, anchor.width_m, height};
        box.heading_rad = heading;
        if (!has_ground[j]) ++out.counts.no_ground_boxes;
        emit_world_box(out, box, f, fi, track.frames[j].points.size(),
                       score_of(track.frames[j].points.size(), n, config));
    }
}

}  // namespace

BoxesResult interpret_boxes(std::span<const TrackPoints> tracks,
                            std::span<const FrameContext> frames,
                            const BoxesConfig& config,
                            const completion::PointCompleter& completer) {
    std::vector<TrackOut> outs(tracks.size());
    tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t t) {
        const TrackPoints& track = tracks[t];
        TrackOut& out = outs[t];
        out.track.id = track.id;
        out.track.class_id = track.class_id;
        Scratch s;
        // Drop empty frames; world points per frame.
        TrackPoints kept;
        kept.id = track.id;
        kept.class_id = track.class_id;
        for (const ObjectFrame& f : track.frames)
            if (!f.points.empty() && f.frame < frames.size()) kept.frames.push_back(f);
        if (kept.frames.empty()) return;
        std::vector<std::vector<Eigen::Vector3d>> world(kept.frames.size());
        for (std::size_t j = 0; j < kept.frames.size(); ++j) {
            const core::SE3& T = frames[kept.frames[j].frame].T_world_vehicle;
            world[j].reserve(kept.frames[j].points.size());
            for (const Eigen::Vector3d& p : kept.frames[j].points)
                world[j].push_back(T * p);
        }
        const completion::SizePrior prior = config.priors[static_cast<std::size_t>(track.class_id)];
        const double view_slide_m = prior.valid() ? 0.5 * prior.length_m : 1.0;
        const MotionEstimate motion = classify_motion(world, view_slide_m, config.motion);
        out.track.motion = motion.state;
        out.counts.tracks = 1;
        out.counts.single_frame_tracks = motion.single_frame ? 1 : 0;
        if (motion.state == core::MotionState::kStatic) {
            out.counts.static_tracks = 1;
            process_static(kept, world, frames, config, completer, s, out);
        } else {
            out.counts.dynamic_tracks = 1;
            process_dynamic(kept, world, frames, config, completer, s, out);
        }
        out.counts.boxes = out.track.boxes.size();
    });
    BoxesResult result;
    for (TrackOut& o : outs) {
        if (o.track.boxes.empty()) continue;
        BoxesCounts& c = result.counts;
        const BoxesCounts& d = o.counts;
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
        result.tracks.push_back(std::move(o.track));
    }
    return result;
}

}  // namespace zopp::boxes
