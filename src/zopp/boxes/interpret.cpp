// SPDX-License-Identifier: MIT
#include "zopp/boxes/interpret.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <tbb/parallel_for.h>

#include "zopp/boxes/axis_choice.hpp"
#include "zopp/boxes/fps.hpp"
#include "zopp/boxes/height.hpp"
#include "zopp/boxes/quantile.hpp"
#include "zopp/boxes/trim.hpp"
#include "zopp/core/angle.hpp"
#include "zopp/core/box.hpp"

namespace zopp::boxes {

namespace {

constexpr double kPi = std::numbers::pi;
// Thinner than this (about the LiDAR's range noise) counts as collinear: the width is floored.
constexpr double kCollinearWidth_m = 0.02;
// Classes with a shorter prior length skip the multi-frame support filter (pedestrians).
constexpr double kSupportMinLength_m = 1.5;

// The quantile of a copy (the callers reuse their samples).
double quantile(const std::vector<double>& values, double q) {
    std::vector<double> copy = values;
    return quantile_in_place(copy, q);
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

// One axis of a box of known size placed on observed extremes [lo, hi] seen from sensor_pos:
// the observed faces are kept and the box extends away from the sensor; centred on the extremes
// when they already span the size or the sensor lies between them.
double place_on_faces(double lo, double hi, double sensor_pos, double size) {
    if (hi - lo >= size || (sensor_pos >= lo && sensor_pos <= hi)) return 0.5 * (lo + hi);
    return sensor_pos < lo ? lo + 0.5 * size : hi - 0.5 * size;
}

// A class whose prior is at least 1.5 times longer than wide (vehicles, riders): its length
// follows its motion and the road.
bool elongated_class(const completion::SizePrior& prior) {
    return prior.valid() && prior.length_m >= 1.5 * prior.width_m;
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
    bool axis_from_view = false;  ///< the length is not the longer side: the view said so
};

struct Scratch {
    std::vector<double> fps;
    std::vector<Eigen::Vector3d> strided;
    std::vector<Eigen::Vector3d> sampled;
    std::vector<Eigen::Vector2d> bev;
    std::vector<Eigen::Vector3d> local;
    std::vector<Eigen::Vector2d> views;
    std::vector<std::pair<long, long>> cells;
    std::vector<std::pair<long, long>> unique_cells;
    std::vector<std::pair<std::array<long, 3>, std::size_t>> voxel_frames;
    std::vector<std::array<long, 3>> supported_voxels;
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
/// long_axis_hint: a direction (rad) the long axis should follow (the motion), if known;
/// second_hint: another estimate of it, which also keeps the L-shape's yaw when near it.
/// road_axis: for a static object, the direction (rad) of the road, the ego's heading nearby;
/// the long axis follows it when the extents do not tell (see BoxesConfig).
Fit fit_object(std::span<const Eigen::Vector3d> points,
               std::span<const Eigen::Vector2d> viewpoints,
               core::ClassId class_id,
               std::optional<double> long_axis_hint,
               const BoxesConfig& config,
               const completion::PointCompleter& completer,
               Scratch& s,
               std::optional<double> road_axis = std::nullopt,
               std::optional<double> second_hint = std::nullopt) {
    Fit fit;
    // 1. Farthest-point sample (of a stride subsample when the aggregate is huge: FPS costs
    // points x samples, and a dense aggregate's stride sample keeps its extent to centimetres).
    std::span<const Eigen::Vector3d> source = points;
    if (points.size() > config.initial_fit_max_points) {
        const std::size_t stride =
            (points.size() + config.initial_fit_max_points - 1) / config.initial_fit_max_points;
        s.strided.clear();
        for (std::size_t i = 0; i < points.size(); i += stride)
            s.strided.push_back(points[i]);
        source = s.strided;
    }
    // Clouds up to twice the sample size are kept whole: thinning them would save little and
    // lose points.
    const std::size_t k =
        source.size() <= 2 * config.fps_points ? source.size() : config.fps_points;
    const std::vector<std::size_t> idx = farthest_point_sampling(source, k, s.fps);
    s.sampled.clear();
    s.bev.clear();
    fit.z_min = std::numeric_limits<double>::infinity();
    fit.z_max = -fit.z_min;
    for (const std::size_t i : idx) {
        s.sampled.push_back(source[i]);
        s.bev.push_back(source[i].head<2>());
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
    } else {
        const completion::SizePrior prior = config.priors[static_cast<std::size_t>(class_id)];
        if (elongated_class(prior) && !fit.few_points) {
            // Which face the sensor sees decides (axis_choice.hpp): a 1.8 m face seen from
            // behind is a width, whatever the other extent.
            const completion::SizePrior p = completion::with_spreads(prior);
            const AxisChoice choice = choose_length_axis(
                rect, viewpoints, {p.length_m, p.width_m, p.length_sd_m, p.width_sd_m}, road_axis);
            yaw = choice.yaw_rad;
            fit.axis_from_view = !choice.longer_is_length;
        } else if (rect.extent2_m > rect.extent1_m) {
            yaw = rect.yaw_rad + kPi / 2.0;
        }
    }
    yaw = std::fmod(yaw, kPi);
    // A vehicle moves along its length: an L-shape yaw far from the motion (a truck's cab and
    // cargo box, a partial view) loses to the motion direction.
    if (long_axis_hint && !fit.few_points &&
        angle_gap(yaw, *long_axis_hint, kPi) > config.max_yaw_from_motion_rad &&
        (!second_hint || angle_gap(yaw, *second_hint, kPi) > config.max_yaw_from_motion_rad)) {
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
    const completion::SizePrior& prior = config.priors[static_cast<std::size_t>(class_id)];
    completion::CompletionResult done = completer.complete(
        {class_id, s.local, s.views,
         prior.valid() ? std::optional<completion::SizePrior>(prior) : std::nullopt});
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
    if (!fit.few_points && std::min(fit.length_m, fit.width_m) < kCollinearWidth_m)
        fit.collinear = true;
    return fit;
}

/// Ground height (vehicle frame of `frame`) under a footprint's centre, if the frame has a
/// ground model. The model (zopp::ground) is valid at every range: cells the object shadows, or
/// that hold walls and hedges, take the plane of the road around them.
std::optional<double> ground_near(const FrameContext& frame,
                                  const Eigen::Vector2d& center_vehicle) {
    if (frame.ground.empty()) return std::nullopt;
    return frame.ground.ground_height_m(center_vehicle.x(), center_vehicle.y());
}

// The bottom goes down to the ground when the lowest point is near it, or when the object is
// of a class that stands on the ground and its top is within 1.5 typical heights of it (only
// the roof of a car behind another car is seen).
double box_bottom(double z_min,
                  double z_max,
                  std::optional<double> ground,
                  double prior_height_m,
                  const BoxesConfig& config) {
    if (!ground) return z_min;
    if (z_min - *ground <= config.ground_snap_m) return std::min(z_min, *ground);
    if (prior_height_m > 0.0 && z_max - *ground <= 1.5 * prior_height_m) return *ground;
    return z_min;
}

// The height interval one view gives (height.hpp): at least the highest return above the
// bottom; at most where the next beam above that return passes (the object would have returned
// it). Without beam elevations, the returns alone (at most the highest return too), except for
// a few-point view, which says nothing of the top.
HeightInterval view_height(std::span<const Eigen::Vector3d> points_vehicle,
                           double bottom_z,
                           const FrameContext& frame,
                           const BoxesConfig& config) {
    HeightInterval h;
    if (points_vehicle.empty()) return h;
    const Eigen::Vector3d* top = &points_vehicle[0];
    for (const Eigen::Vector3d& p : points_vehicle)
        if (p.z() > top->z()) top = &p;
    h.at_least_m = std::max(0.0, top->z() - bottom_z);
    const bool beams = std::any_of(frame.lidars.begin(), frame.lidars.end(),
                                   [](const LidarBeams& l) { return !l.elevations_rad.empty(); });
    if (beams) {
        const double ceiling = beam_ceiling_z(*top, frame.lidars, config.beams.gap_rad);
        if (std::isfinite(ceiling)) h.at_most_m = std::max(h.at_least_m, ceiling - bottom_z);
    } else if (points_vehicle.size() >= config.min_fit_points) {
        h.at_most_m = h.at_least_m;
    }
    return h;
}

// One height per object from its views' intervals and its class's height distribution.
double object_height(std::span<const HeightInterval> views,
                     core::ClassId class_id,
                     const BoxesConfig& config,
                     BoxesCounts& counts) {
    const HeightInterval i = combine_intervals(views, config.anchor_quantile);
    const completion::SizePrior raw = config.priors[static_cast<std::size_t>(class_id)];
    const completion::SizePrior p = completion::with_spreads(raw);
    const HeightPrior prior =
        raw.height_m > 0.0 ? HeightPrior{p.height_m, p.height_sd_m} : HeightPrior{};
    if (!std::isfinite(i.at_most_m) && prior.mean_m > i.at_least_m) ++counts.clipped_top_fits;
    return std::max(config.min_size_m, expected_height(i.at_least_m, i.at_most_m, prior));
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

/// The points of the largest 8-connected group of occupied BEV cells of size gap_m (ties: the
/// group of the lowest cell). Deterministic; all points when there are fewer than 5.
void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s) {
    out.clear();
    if (points.size() < 5 || gap_m <= 0.0) {
        out = points;
        return;
    }
    // Cell of each point, cells sorted and deduplicated; union-find over neighbouring cells.
    auto& cells = s.cells;
    cells.clear();
    for (const Eigen::Vector3d& p : points)
        cells.emplace_back(static_cast<long>(std::floor(p.x() / gap_m)),
                           static_cast<long>(std::floor(p.y() / gap_m)));
    auto& unique = s.unique_cells;
    unique = cells;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    std::vector<std::size_t> parent(unique.size());
    for (std::size_t i = 0; i < parent.size(); ++i)
        parent[i] = i;
    const auto find = [&](std::size_t i) {
        while (parent[i] != i)
            i = parent[i] = parent[parent[i]];
        return i;
    };
    for (std::size_t i = 0; i < unique.size(); ++i) {
        for (long dx = -1; dx <= 1; ++dx) {
            for (long dy = -1; dy <= 1; ++dy) {
                const std::pair<long, long> n(unique[i].first + dx, unique[i].second + dy);
                const auto it = std::lower_bound(unique.begin(), unique.end(), n);
                if (it == unique.end() || *it != n) continue;
                const std::size_t a = find(i),
                                  b = find(static_cast<std::size_t>(it - unique.begin()));
                if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
        }
    }
    std::vector<std::size_t> count(unique.size(), 0);
    std::vector<std::size_t> root_of_point(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        const auto it = std::lower_bound(unique.begin(), unique.end(), cells[k]);
        root_of_point[k] = find(static_cast<std::size_t>(it - unique.begin()));
        ++count[root_of_point[k]];
    }
    std::size_t best = 0;
    for (std::size_t r = 0; r < count.size(); ++r)
        if (count[r] > count[best]) best = r;
    for (std::size_t k = 0; k < points.size(); ++k)
        if (root_of_point[k] == best) out.push_back(points[k]);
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
    c.axis_from_view += fit.axis_from_view ? 1 : 0;
}

// The multi-frame support filter of a static aggregate: points of voxels (world frame, side
// support_voxel_m) that at least support_min_frames frames hit. Mislabelled returns (a mask
// bleeding onto the road beside a car, or onto its neighbour) come from a frame or two at a
// place; the object's own surface is hit from frame to frame. Left as it is when the track has
// fewer frames than twice the minimum, or when the filter would keep less than half the points
// (a far object whose sparse returns rarely hit a voxel twice).
void supported_points(std::span<const std::vector<Eigen::Vector3d>> world,
                      const BoxesConfig& config,
                      std::vector<Eigen::Vector3d>& all,
                      BoxesCounts& counts,
                      Scratch& s) {
    if (config.support_voxel_m <= 0.0 || config.support_min_frames < 2 ||
        world.size() < 2 * config.support_min_frames) {
        return;
    }
    // (voxel, frame) pairs, sorted: a voxel's distinct frames are then a run.
    auto& keys = s.voxel_frames;
    keys.clear();
    const double inv = 1.0 / config.support_voxel_m;
    const auto voxel_of = [inv](const Eigen::Vector3d& p) {
        return std::array<long, 3>{static_cast<long>(std::floor(p.x() * inv)),
                                   static_cast<long>(std::floor(p.y() * inv)),
                                   static_cast<long>(std::floor(p.z() * inv))};
    };
    for (std::size_t j = 0; j < world.size(); ++j)
        for (const Eigen::Vector3d& p : world[j])
            keys.emplace_back(voxel_of(p), j);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    auto& supported = s.supported_voxels;
    supported.clear();
    for (std::size_t a = 0; a < keys.size();) {
        std::size_t b = a;
        while (b < keys.size() && keys[b].first == keys[a].first)
            ++b;
        if (b - a >= config.support_min_frames) supported.push_back(keys[a].first);
        a = b;
    }
    std::vector<Eigen::Vector3d> kept;
    kept.reserve(all.size());
    for (const Eigen::Vector3d& p : all)
        if (std::binary_search(supported.begin(), supported.end(), voxel_of(p))) kept.push_back(p);
    if (2 * kept.size() < all.size()) return;
    counts.unsupported_points += all.size() - kept.size();
    all = std::move(kept);
}

// The extensions' test of a box in a frame without labels (BoxesConfig::extend_*): the frame's
// returns within extend_margin_m of the box's footprint and more than extend_clearance_m above
// its bottom (so that the road under it does not count).
double extension_floor_m(const core::Box3& box_vehicle, const BoxesConfig& config) {
    return box_vehicle.center.z() - 0.5 * box_vehicle.size.z() + config.extend_clearance_m;
}
std::size_t returns_in_box(const core::Box3& box_vehicle,
                           const FrameContext& f,
                           const BoxesConfig& config) {
    return f.obstacles.count_in_box(box_vehicle, extension_floor_m(box_vehicle, config),
                                    config.extend_margin_m);
}
std::size_t extension_min_returns(const BoxesConfig& config) {
    return std::max<std::size_t>(1, config.extend_min_points);
}

// The vertical extent of a static object: per observed frame its bottom (vehicle frame) from the
// frame's own returns and ground, and the height interval of that view; one height from all
// views; the world bottom (for the frames it is extended into) the median of the frames'.
struct StaticVertical {
    std::vector<double> bottom_vehicle;
    std::vector<char> grounded;
    double bottom_world = 0.0;
    double height = 0.0;
};
StaticVertical static_vertical(const TrackPoints& track,
                               std::span<const FrameContext> frames,
                               const Fit& fit,
                               const BoxesConfig& config,
                               BoxesCounts& counts) {
    const double prior_height_m = config.priors[static_cast<std::size_t>(track.class_id)].height_m;
    StaticVertical v;
    std::vector<HeightInterval> views;
    std::vector<double> world_bottoms;
    for (const ObjectFrame& of : track.frames) {
        const FrameContext& f = frames[of.frame];
        const Eigen::Vector3d c_v =
            f.T_world_vehicle.inverse() * Eigen::Vector3d(fit.center.x(), fit.center.y(), 0.0);
        double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
        for (const Eigen::Vector3d& p : of.points) {
            z_min = std::min(z_min, p.z());
            z_max = std::max(z_max, p.z());
        }
        const std::optional<double> g = ground_near(f, c_v.head<2>());
        const double bottom = box_bottom(z_min, z_max, g, prior_height_m, config);
        v.bottom_vehicle.push_back(bottom);
        v.grounded.push_back(g.has_value() ? 1 : 0);
        views.push_back(view_height(of.points, bottom, f, config));
        world_bottoms.push_back(
            (f.T_world_vehicle * Eigen::Vector3d(c_v.x(), c_v.y(), bottom)).z());
    }
    v.height = object_height(views, track.class_id, config, counts);
    v.bottom_world = quantile(world_bottoms, 0.5);
    return v;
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
        // Trimmed only where each end's trim is a handful of points (>= 5): below that the
        // extreme points are as likely a sparse face (the few returns of a car's side seen at
        // a grazing angle) as a stray return, and the per-frame largest cluster and the support
        // filter have already dropped the scattered ones. Gaps, not counts, decide (trim.hpp).
        const double t = static_cast<double>(all.size()) * config.outlier_trim_fraction >= 5.0
                             ? config.outlier_trim_fraction
                             : 0.0;
        const double g = config.outlier_gap_m, m = config.outlier_margin_m;
        const TrimmedInterval ia = trimmed_interval(a, t, g, m), ib = trimmed_interval(b, t, g, m);
        const TrimmedInterval iz = trimmed_interval(z, t, g, m);
        const double a0 = ia.lo, a1 = ia.hi, b0 = ib.lo, b1 = ib.hi, z0 = iz.lo, z1 = iz.hi;
        // trimmed_interval sorted a, b, z: the points are tested against their projections again.
        inliers.clear();
        for (const Eigen::Vector3d& p : all) {
            const Eigen::Vector2d q = to_local(p.head<2>(), r.center, r.yaw_rad);
            if (q.x() >= a0 && q.x() <= a1 && q.y() >= b0 && q.y() <= b1 && p.z() >= z0 &&
                p.z() <= z1)
                inliers.push_back(p);
        }
        if (inliers.empty()) inliers = all;
    }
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
    std::size_t j = 0;  // the next observed frame
    for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        if (j < track.frames.size() && track.frames[j].frame == fi) {
            if (!v.grounded[j]) ++out.counts.no_ground_boxes;
            emit_world_box(out, box, frames[fi], fi, track.frames[j].points.size(), score);
            // z from the frame's own bottom: a pose's z error (nuScenes poses keep the road's
            // pitch at z = 0) moves the world box, not the object in the frame.
            out.track.boxes.back().box.center.z() = v.bottom_vehicle[j] + 0.5 * v.height;
            ++j;
            continue;
        }
        // The static extension (BoxesConfig::static_extend).
        if (!config.static_extend || frames[fi].obstacles.empty()) continue;
        const std::size_t returns = returns_in_box(
            core::transform_box(frames[fi].T_world_vehicle.inverse(), box), frames[fi], config);
        if (returns < extension_min_returns(config)) continue;
        ++out.counts.extended_boxes;
        emit_world_box(out, box, frames[fi], fi, returns, score);
    }
}

// Where on its path a dynamic object is in a frame without its labels: the predicted world box
// moved onto the frame's LiDAR returns near it (within dynamic_search_margin_m of its footprint,
// above the clearance), keeping the faces those returns show and extending away from the sensor
// as the refit with the anchor does. nullopt with too few returns.
struct Located {
    core::Box3 box_world;
    std::size_t returns = 0;
};
std::optional<Located> locate_on_returns(const core::Box3& predicted_world,
                                         const FrameContext& f,
                                         const BoxesConfig& config,
                                         Scratch& s) {
    const std::size_t min_returns = extension_min_returns(config);
    const core::Box3 box_v = core::transform_box(f.T_world_vehicle.inverse(), predicted_world);
    s.local.clear();
    f.obstacles.collect_in_box(box_v, extension_floor_m(box_v, config),
                               config.dynamic_search_margin_m, s.local);
    if (s.local.size() < min_returns) return std::nullopt;
    const double yaw = box_v.heading_rad;
    const Eigen::Vector2d c0 = box_v.center.head<2>();
    double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
    for (const Eigen::Vector3d& p : s.local) {
        const Eigen::Vector2d q = to_local(p.head<2>(), c0, yaw);
        lo_x = std::min(lo_x, q.x());
        hi_x = std::max(hi_x, q.x());
        lo_y = std::min(lo_y, q.y());
        hi_y = std::max(hi_y, q.y());
    }
    const Eigen::Vector2d sensor = to_local(f.sensor_vehicle.head<2>(), c0, yaw);
    core::Box3 located_v = box_v;
    const Eigen::Vector2d local(place_on_faces(lo_x, hi_x, sensor.x(), box_v.size.x()),
                                place_on_faces(lo_y, hi_y, sensor.y(), box_v.size.y()));
    located_v.center.head<2>() = from_local(local, c0, yaw);
    const std::size_t returns = returns_in_box(located_v, f, config);
    if (returns < min_returns) return std::nullopt;
    return Located{core::transform_box(f.T_world_vehicle, located_v), returns};
}

// The dynamic extension (BoxesConfig::dynamic_extend_frames). The 2D stage misses a car while it
// is far and small, or for a few frames behind another; the LiDAR does not. Into the frames
// before the track's first observation and after its last, the box is carried on at the end's
// smoothed velocity and moved onto the returns near it (locate_on_returns), each located box
// the start of the next prediction, up to the configured number of frames and until two
// frames in a row have too few returns; into the frames of a gap between two observations,
// the box is interpolated between them and located the same way.
void extend_dynamic(const TrackPoints& track,
                    const SmoothedTrajectory& smooth,
                    const std::vector<core::Box3>& world_boxes,
                    std::span<const FrameContext> frames,
                    const BoxesConfig& config,
                    Scratch& s,
                    TrackOut& out) {
    const std::size_t n = track.frames.size();
    if (n < 2 || world_boxes.size() != n) return;
    const auto emit = [&](const Located& l, std::size_t fi) {
        ++out.counts.extended_boxes;
        // Ranked below the observed boxes: the position comes from a prediction.
        emit_world_box(out, l.box_world, frames[fi], fi, l.returns,
                       config.dynamic_extend_score * score_of(l.returns, n, config));
    };
    for (const int dir : {-1, 1}) {
        const std::size_t j_end = dir < 0 ? 0 : n - 1;
        const std::size_t f_end = track.frames[j_end].frame;
        core::Box3 last = world_boxes[j_end];
        double t_last = frames[f_end].timestamp_s;
        const Eigen::Vector2d velocity = smooth.velocity_mps[j_end];
        std::size_t misses = 0;
        for (std::size_t k = 1; k <= config.dynamic_extend_frames; ++k) {
            if (dir < 0 && k > f_end) break;
            const std::size_t fi = dir < 0 ? f_end - k : f_end + k;
            if (fi >= frames.size()) break;
            const FrameContext& f = frames[fi];
            if (f.obstacles.empty()) break;
            core::Box3 predicted = last;
            predicted.center.head<2>() += velocity * (f.timestamp_s - t_last);
            const std::optional<Located> l = locate_on_returns(predicted, f, config, s);
            if (!l) {
                if (++misses >= 2) break;
                continue;
            }
            misses = 0;
            emit(*l, fi);
            last = l->box_world;
            t_last = f.timestamp_s;
        }
    }
    for (std::size_t j = 0; j + 1 < n; ++j) {
        const std::size_t fa = track.frames[j].frame;
        const std::size_t fb = track.frames[j + 1].frame;
        const double ta = frames[fa].timestamp_s;
        const double tb = frames[fb].timestamp_s;
        for (std::size_t fi = fa + 1; fi < fb && tb > ta; ++fi) {
            const FrameContext& f = frames[fi];
            if (f.obstacles.empty()) continue;
            const double w = (f.timestamp_s - ta) / (tb - ta);
            core::Box3 predicted = world_boxes[j];
            predicted.center = (1.0 - w) * world_boxes[j].center + w * world_boxes[j + 1].center;
            if (const std::optional<Located> l = locate_on_returns(predicted, f, config, s))
                emit(*l, fi);
        }
    }
    std::sort(out.track.boxes.begin(), out.track.boxes.end(),
              [](const core::TrackBox& a, const core::TrackBox& b) { return a.frame < b.frame; });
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
    std::vector<Eigen::Vector2d> centroids(n);
    for (std::size_t j = 0; j < n; ++j) {
        times[j] = frames[track.frames[j].frame].timestamp_s;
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
    // be the one that is off (10 degrees on the same truck). The fits below keep their own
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
    // Frames without enough speed take the nearest moving frame's direction.
    const auto fill = [n](const std::vector<std::optional<double>>& travel) {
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
    };
    std::vector<std::optional<double>> direction = fill(travel_centroid);
    const std::vector<std::optional<double>> direction_icp = fill(travel_icp);
    for (std::size_t j = 0; j < n; ++j)
        if (!direction[j]) direction[j] = direction_icp[j];
    if (!direction[0]) ++out.counts.heading_without_motion;

    // Initial fits per frame, in the vehicle frame, the long axis following the motion.
    std::vector<Fit> fits(n);
    std::vector<double> lengths, widths;
    for (std::size_t j = 0; j < n; ++j) {
        const FrameContext& f = frames[track.frames[j].frame];
        const double ego_yaw = f.T_world_vehicle.yaw_rad();
        std::optional<double> hint, second_hint;
        if (direction[j]) hint = *direction[j] - ego_yaw;
        if (direction_icp[j]) second_hint = *direction_icp[j] - ego_yaw;
        const Eigen::Vector2d view = f.sensor_vehicle.head<2>();
        fits[j] = fit_object(track.frames[j].points, std::span(&view, 1), track.class_id, hint,
                             config, completer, s, std::nullopt, second_hint);
        count_fit(fits[j], out.counts);
        if (!fits[j].few_points && !fits[j].collinear) {
            lengths.push_back(fits[j].length_m);
            widths.push_back(fits[j].width_m);
        }
    }
    const double prior_height_m = config.priors[static_cast<std::size_t>(track.class_id)].height_m;
    // Anchor: one size per track from the distribution of the initial boxes.
    Fit anchor;
    anchor.length_m = quantile(lengths, config.anchor_quantile);
    anchor.width_m = quantile(widths, config.anchor_quantile);
    anchor.few_points = lengths.empty();
    apply_fallback_size(anchor, track.class_id, config);

    // Refit with the anchor: the box keeps the visible faces and extends away from the sensor.
    std::vector<Eigen::Vector2d> centers(n);
    std::vector<double> yaw_world(n), bottoms(n);
    std::vector<HeightInterval> views;
    std::vector<bool> has_ground(n);
    for (std::size_t j = 0; j < n; ++j) {
        const FrameContext& f = frames[track.frames[j].frame];
        const Fit& fit = fits[j];
        const Eigen::Vector2d sensor =
            to_local(f.sensor_vehicle.head<2>(), fit.center, fit.yaw_rad);
        const Eigen::Vector2d local(place_on_faces(fit.lo_x, fit.hi_x, sensor.x(), anchor.length_m),
                                    place_on_faces(fit.lo_y, fit.hi_y, sensor.y(), anchor.width_m));
        const Eigen::Vector2d c_v = from_local(local, fit.center, fit.yaw_rad);
        const Eigen::Vector3d c_w = f.T_world_vehicle * Eigen::Vector3d(c_v.x(), c_v.y(), 0.0);
        centers[j] = c_w.head<2>();
        yaw_world[j] = fit.yaw_rad + f.T_world_vehicle.yaw_rad();
        const std::optional<double> g = ground_near(f, c_v);
        has_ground[j] = g.has_value();
        bottoms[j] = box_bottom(fit.z_min, fit.z_max, g, prior_height_m, config);
        views.push_back(view_height(track.frames[j].points, bottoms[j], f, config));
    }
    const double height = object_height(views, track.class_id, config, out.counts);
    const SmoothedTrajectory smooth = smooth_trajectory(times, centers, config.smoothing);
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
        if (direction[j]) {
            const double moving_to =
                v.norm() >= config.heading_min_speed_mps ? std::atan2(v.y(), v.x()) : *direction[j];
            heading = (square || fits[j].few_points) ? core::wrap_angle_rad(moving_to)
                                                     : resolve_pi(yaw_world[j], moving_to);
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
        world_boxes.push_back(box);
    }
    if (config.dynamic_extend_frames > 0)
        extend_dynamic(track, smooth, world_boxes, frames, config, s, out);
}

// Per frame, only the largest cluster is kept (BEV cells of cluster_gap_m joined by
// 8-connectivity): mislabelled returns elsewhere in the scene (mask bleeding, wrong
// associations) are scattered and small, the object itself is one dense blob. Empty frames go.
TrackPoints clustered(const TrackPoints& track,
                      std::span<const FrameContext> frames,
                      const BoxesConfig& config,
                      BoxesCounts& counts) {
    Scratch s;
    TrackPoints kept;
    kept.id = track.id;
    kept.class_id = track.class_id;
    for (const ObjectFrame& f : track.frames) {
        if (f.points.empty() || f.frame >= frames.size()) continue;
        ObjectFrame g;
        g.frame = f.frame;
        largest_cluster(f.points, config.cluster_gap_m, g.points, s);
        counts.outlier_points += f.points.size() - g.points.size();
        if (!g.points.empty()) kept.frames.push_back(std::move(g));
    }
    return kept;
}

// One track: its motion state, then the static or the dynamic path.
void interpret_track(const TrackPoints& kept,
                     std::span<const FrameContext> frames,
                     const BoxesConfig& config,
                     const completion::PointCompleter& completer,
                     TrackOut& out) {
    out.track.id = kept.id;
    out.track.class_id = kept.class_id;
    if (kept.frames.empty()) return;
    Scratch s;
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
        process_static(kept, world, frames, config, completer, s, out);
    } else {
        out.counts.dynamic_tracks = 1;
        process_dynamic(kept, motion, world, frames, config, completer, s, out);
    }
    out.counts.boxes = out.track.boxes.size();
}

}  // namespace

BoxesResult interpret_boxes(std::span<const TrackPoints> tracks,
                            std::span<const FrameContext> frames,
                            const BoxesConfig& config,
                            const completion::PointCompleter& completer) {
    std::vector<TrackOut> outs(tracks.size());
    std::vector<TrackPoints> kept(tracks.size());
    tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t t) {
        kept[t] = clustered(tracks[t], frames, config, outs[t].counts);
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
        c.unsupported_points += d.unsupported_points;
        c.extended_boxes += d.extended_boxes;
        c.clipped_top_fits += d.clipped_top_fits;
        c.axis_from_view += d.axis_from_view;
        result.tracks.push_back(std::move(o.track));
    }
    result.priors = learned;
    return result;
}

}  // namespace zopp::boxes
