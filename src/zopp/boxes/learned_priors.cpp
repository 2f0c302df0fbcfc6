// SPDX-License-Identifier: MIT
#include "zopp/boxes/learned_priors.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/lshape.hpp"
#include "zopp/boxes/quantile.hpp"

namespace zopp::boxes {

namespace {

struct Size3 {
    double length_m = 0.0, width_m = 0.0, height_m = 0.0;
};

// The size one view shows, if it is well observed (LearnedPriorConfig).
std::optional<Size3> view_size(const ObjectFrame& of,
                               const FrameContext& f,
                               const LearnedPriorConfig& config) {
    if (of.points.size() < config.min_points) return std::nullopt;
    std::vector<Eigen::Vector2d> bev;
    double z_min = of.points.front().z(), z_max = z_min;
    for (const Eigen::Vector3d& p : of.points) {
        bev.push_back(p.head<2>());
        z_min = std::min(z_min, p.z());
        z_max = std::max(z_max, p.z());
    }
    const Rect2 r = *fit_lshape(bev, LShapeConfig{});
    const Eigen::Vector2d d = f.sensor_vehicle.head<2>() - r.center;
    if (!(d.norm() <= config.max_range_m) || !(d.norm() > 0.0)) return std::nullopt;
    const double c = std::cos(r.yaw_rad) * d.x() / d.norm() + std::sin(r.yaw_rad) * d.y() / d.norm();
    if (std::min(c * c, 1.0 - c * c) < config.min_squareness) return std::nullopt;
    // The bottom: the local ground where it is just below the lowest return (wheels are seen
    // down to a few centimetres above the road near the sensor), else the lowest return.
    std::vector<float> scratch;
    const double radius = 0.5 * std::max(r.extent1_m, r.extent2_m) + 1.0;
    const std::optional<double> g =
        f.ground.median_height(r.center.x() - radius, r.center.y() - radius,
                               r.center.x() + radius, r.center.y() + radius, scratch);
    const double bottom = g && *g <= z_min && z_min - *g < 0.5 ? *g : z_min;
    return Size3{std::max(r.extent1_m, r.extent2_m), std::min(r.extent1_m, r.extent2_m),
                 z_max - bottom};
}

// Median and the MAD's normal-consistent spread, floored at 5% of the median (the extents'
// own noise: a beam's azimuth step near the sensor).
std::pair<double, double> median_spread(std::vector<double> v) {
    const double m = quantile_in_place(v, 0.5);
    for (double& x : v)
        x = std::abs(x - m);
    const double mad = quantile_in_place(v, 0.5);
    return {m, std::max(1.4826 * mad, 0.05 * m)};
}

}  // namespace

LearnedPriors learn_size_priors(std::span<const TrackPoints> tracks,
                                std::span<const FrameContext> frames,
                                const std::array<completion::SizePrior, core::kNumClasses>& table,
                                const LearnedPriorConfig& config) {
    LearnedPriors out;
    std::array<std::array<std::vector<double>, 3>, core::kNumClasses> sizes;
    for (const TrackPoints& t : tracks) {
        const auto c = static_cast<std::size_t>(t.class_id);
        if (c >= core::kNumClasses || !table[c].valid() || !config.enabled) continue;
        std::array<std::vector<double>, 3> views;
        for (const ObjectFrame& of : t.frames) {
            if (of.frame >= frames.size()) continue;
            if (const auto s = view_size(of, frames[of.frame], config)) {
                views[0].push_back(s->length_m);
                views[1].push_back(s->width_m);
                views[2].push_back(s->height_m);
            }
        }
        if (views[0].empty()) continue;
        ++out[c].objects;  // each object counts once: the median of its good views
        for (std::size_t k = 0; k < 3; ++k)
            sizes[c][k].push_back(quantile_in_place(views[k], 0.5));
    }
    for (std::size_t c = 0; c < core::kNumClasses; ++c) {
        out[c].prior = completion::with_spreads(table[c]);
        if (!table[c].valid() || out[c].objects < std::max<std::size_t>(1, config.min_objects))
            continue;
        out[c].learned = true;
        completion::SizePrior& p = out[c].prior;
        std::tie(p.length_m, p.length_sd_m) = median_spread(sizes[c][0]);
        std::tie(p.width_m, p.width_sd_m) = median_spread(sizes[c][1]);
        std::tie(p.height_m, p.height_sd_m) = median_spread(sizes[c][2]);
    }
    return out;
}

}  // namespace zopp::boxes
