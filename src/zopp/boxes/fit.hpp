// SPDX-License-Identifier: MIT
// One fit of an object's footprint (paper 3.3.2, the steps of a box): farthest-point sample,
// L-shape, which axis is the length, completion, the final extents. Shared by the static and
// the dynamic path of interpret.cpp, with the small frame helpers they both use. Pure.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/quantile.hpp"
#include "zopp/core/angle.hpp"

namespace zopp::boxes::detail {

inline constexpr double kPi = std::numbers::pi;

// The quantile of a copy (the callers reuse their samples).
inline double quantile(const std::vector<double>& values, double q) {
    std::vector<double> copy = values;
    return quantile_in_place(copy, q);
}

// Angle difference modulo `period`, in [0, period / 2].
inline double angle_gap(double a, double b, double period) {
    double d = std::fmod(std::abs(a - b), period);
    return std::min(d, period - d);
}

// The one of yaw + k pi closest to `direction`.
inline double resolve_pi(double yaw, double direction) {
    return angle_gap(yaw, direction, 2.0 * kPi) <= kPi / 2.0 ? core::wrap_angle_rad(yaw)
                                                             : core::wrap_angle_rad(yaw + kPi);
}

// One axis of a box of known size placed on observed extremes [lo, hi] seen from sensor_pos:
// the observed faces are kept and the box extends away from the sensor; centred on the extremes
// when they already span the size or the sensor lies between them.
inline double place_on_faces(double lo, double hi, double sensor_pos, double size) {
    if (hi - lo >= size || (sensor_pos >= lo && sensor_pos <= hi)) return 0.5 * (lo + hi);
    return sensor_pos < lo ? lo + 0.5 * size : hi - 0.5 * size;
}

// A class whose prior is at least 1.5 times longer than wide (vehicles, riders): its length
// follows its motion and the road.
inline bool elongated_class(const completion::SizePrior& prior) {
    return prior.valid() && prior.length_m >= 1.5 * prior.width_m;
}

// A class whose box encloses a body and the sweep of its limbs (pedestrians: annotated footprints
// 0.9-1.0 m about a torso 0.25 m deep): the returns come from the body at the box's centre, not
// from the box's faces, so the box is centred on them rather than pushed away from the sensor
// behind a visible face.
inline bool body_centred(core::ClassId class_id) {
    return class_id == core::ClassId::kPedestrian;
}

inline Eigen::Vector2d to_local(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    const Eigen::Vector2d d = p - c;
    return {cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y()};
}

inline Eigen::Vector2d from_local(const Eigen::Vector2d& q, const Eigen::Vector2d& c, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    return {c.x() + cs * q.x() - sn * q.y(), c.y() + sn * q.x() + cs * q.y()};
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
    std::optional<core::AxisScores> axis{};  ///< the view's choice of the length axis, if it chose
};

/// Buffers a track's fits reuse.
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
               std::optional<double> second_hint = std::nullopt);

/// Sizes floored, and a prior where the fit has nothing to say.
void apply_fallback_size(Fit& fit, core::ClassId class_id, const BoxesConfig& config);

void count_fit(const Fit& fit, BoxesCounts& c);

}  // namespace zopp::boxes::detail
