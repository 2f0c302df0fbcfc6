// SPDX-License-Identifier: MIT
#include "zopp/boxes/fit.hpp"

#include <algorithm>
#include <limits>

#include "zopp/boxes/axis_choice.hpp"
#include "zopp/boxes/fps.hpp"

namespace zopp::boxes::detail {

namespace {

// Thinner than this (about the LiDAR's range noise) counts as collinear: the width is floored.
constexpr double kCollinearWidth_m = 0.02;

// 1. Farthest-point sample (of a stride subsample when the aggregate is huge: FPS costs
// points x samples, and a dense aggregate's stride sample keeps its extent to centimetres)
// into s.sampled and s.bev; the vertical extent from every point.
void sample_points(std::span<const Eigen::Vector3d> points,
                   const BoxesConfig& config,
                   Scratch& s,
                   Fit& fit) {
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
}

// 3. Which axis is the length: the motion if known, else the larger extent (for elongated
// classes the view decides); then a yaw far from the motion loses to it (rect refitted).
double length_axis_yaw(Rect2& rect,
                       std::span<const Eigen::Vector2d> viewpoints,
                       core::ClassId class_id,
                       std::optional<double> long_axis_hint,
                       std::optional<double> road_axis,
                       std::optional<double> second_hint,
                       const BoxesConfig& config,
                       const Scratch& s,
                       Fit& fit) {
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
            const bool axis2 = choice.cost_axis2 < choice.cost_axis1;  // the choice's own rule
            fit.axis = core::AxisScores{axis2 ? choice.cost_axis2 : choice.cost_axis1,
                                        axis2 ? choice.cost_axis1 : choice.cost_axis2,
                                        choice.longer_is_length, choice.hidden_tie_break};
        } else if (fit.few_points && road_axis && elongated_class(prior)) {
            // Under min_fit_points returns have no shape, and the frame's x axis (a city or
            // global frame) says nothing of the object: the road's direction is the only
            // evidence of a vehicle's axis.
            yaw = *road_axis;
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
    return yaw;
}

// 4. Object-aligned frame at the rectangle's centre; complete there; the final extents.
void complete_extents(const Rect2& rect,
                      double yaw,
                      std::span<const Eigen::Vector2d> viewpoints,
                      core::ClassId class_id,
                      const BoxesConfig& config,
                      const completion::PointCompleter& completer,
                      Scratch& s,
                      Fit& fit) {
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
    const Eigen::Vector2d mid =
        body_centred(class_id)
            ? Eigen::Vector2d(0.5 * (fit.lo_x + fit.hi_x), 0.5 * (fit.lo_y + fit.hi_y))
            : Eigen::Vector2d(0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y));
    // Re-express the observed extremes relative to the new centre.
    fit.lo_x -= mid.x();
    fit.hi_x -= mid.x();
    fit.lo_y -= mid.y();
    fit.hi_y -= mid.y();
    fit.center = from_local(mid, rect.center, yaw);
    fit.yaw_rad = yaw;
}

}  // namespace

Fit fit_object(std::span<const Eigen::Vector3d> points,
               std::span<const Eigen::Vector2d> viewpoints,
               core::ClassId class_id,
               std::optional<double> long_axis_hint,
               const BoxesConfig& config,
               const completion::PointCompleter& completer,
               Scratch& s,
               std::optional<double> road_axis,
               std::optional<double> second_hint) {
    Fit fit;
    sample_points(points, config, s, fit);
    // 2. L-shape (yaw modulo pi/2), or the few-point fallback.
    Rect2 rect;
    if (points.size() < config.min_fit_points) {
        fit.few_points = true;
        rect = rect_at_yaw(s.bev, long_axis_hint.value_or(road_axis.value_or(0.0)));
    } else {
        rect = *fit_lshape(s.bev, config.lshape);
    }
    const double yaw = length_axis_yaw(rect, viewpoints, class_id, long_axis_hint, road_axis,
                                       second_hint, config, s, fit);
    complete_extents(rect, yaw, viewpoints, class_id, config, completer, s, fit);
    if (!fit.few_points && std::min(fit.length_m, fit.width_m) < kCollinearWidth_m)
        fit.collinear = true;
    return fit;
}

void apply_fallback_size(Fit& fit, core::ClassId class_id, const BoxesConfig& config) {
    const completion::SizePrior prior = config.priors[static_cast<std::size_t>(class_id)];
    if (fit.few_points && prior.valid()) {
        fit.length_m = std::max(fit.length_m, prior.length_m);
        fit.width_m = std::max(fit.width_m, prior.width_m);
    }
    fit.length_m = std::max(fit.length_m, config.min_size_m);
    fit.width_m = std::max(fit.width_m, config.min_size_m);
}

void count_fit(const Fit& fit, BoxesCounts& c) {
    c.few_point_fits += fit.few_points ? 1 : 0;
    c.collinear_fits += fit.collinear ? 1 : 0;
    c.completed_fits += fit.completed ? 1 : 0;
    c.axis_from_view += fit.axis_from_view ? 1 : 0;
}

}  // namespace zopp::boxes::detail
