// SPDX-License-Identifier: MIT
#include "zopp/boxes/learned_priors.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>
#include <vector>

#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/lshape.hpp"
#include "zopp/boxes/quantile.hpp"

namespace zopp::boxes {

namespace {

struct Size2 {
    double length_m = 0.0, width_m = 0.0;
};

// The size one view shows, if it is well observed (LearnedPriorConfig).
std::optional<Size2> view_size(const ObjectFrame& of,
                               const FrameContext& f,
                               const completion::SizePrior& table,
                               const LearnedPriorConfig& config) {
    if (of.points.size() < config.min_points) return std::nullopt;
    std::vector<Eigen::Vector2d> bev;
    for (const Eigen::Vector3d& p : of.points)
        bev.push_back(p.head<2>());
    const Rect2 r = *fit_lshape(bev, LShapeConfig{});
    const Eigen::Vector2d d = f.sensor_vehicle.head<2>() - r.center;
    if (!(d.norm() <= config.max_range_m) || !(d.norm() > 0.0)) return std::nullopt;
    const double c =
        std::cos(r.yaw_rad) * d.x() / d.norm() + std::sin(r.yaw_rad) * d.y() / d.norm();
    if (std::min(c * c, 1.0 - c * c) < config.min_squareness) return std::nullopt;
    // Both faces must have returns: an L with two legs, each at least half the table's size
    // (a corner view of one face only, the other hidden or occluded, shows a thin extent).
    const Size2 s{std::max(r.extent1_m, r.extent2_m), std::min(r.extent1_m, r.extent2_m)};
    if (s.width_m < 0.5 * table.width_m || s.length_m < 0.5 * table.length_m) return std::nullopt;
    return s;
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

// One dimension of a class from its n well-observed objects: the normal-normal posterior mean of
// the log's class mean, with the table's mean as the prior and the table's spread standing for
// both the spread of class means between logs and of objects within one (published means of
// one class differ between datasets by about one within-class spread: Lyft cars 4.75 m long,
// KITTI's 3.9): (table + n x median) / (1 + n). One object moves the mean half way, six
// almost all the way. The spread: the objects' own (MAD) from min_objects of them on.
void learn_dimension(std::vector<double> v, std::size_t min_objects, double& mean, double& sd) {
    const auto n = static_cast<double>(v.size());
    const auto [m, spread] = median_spread(std::move(v));
    mean = (mean + n * m) / (1.0 + n);
    if (n >= static_cast<double>(std::max<std::size_t>(1, min_objects))) sd = spread;
}

}  // namespace

LearnedPriors learn_size_priors(std::span<const TrackPoints> tracks,
                                std::span<const FrameContext> frames,
                                const std::array<completion::SizePrior, core::kNumClasses>& table,
                                const LearnedPriorConfig& config) {
    LearnedPriors out;
    std::array<std::array<std::vector<double>, 2>, core::kNumClasses> sizes;
    for (const TrackPoints& t : tracks) {
        const auto c = static_cast<std::size_t>(t.class_id);
        // Elongated classes only: the corner-view test below says both faces show whole only
        // for a box-shaped object; a pedestrian's returns are a slice of a round body.
        if (c >= core::kNumClasses || !table[c].valid() || !config.enabled ||
            table[c].length_m < 1.5 * table[c].width_m)
            continue;
        std::array<std::vector<double>, 2> views;
        for (const ObjectFrame& of : t.frames) {
            if (of.frame >= frames.size()) continue;
            if (const auto s = view_size(of, frames[of.frame], table[c], config)) {
                views[0].push_back(s->length_m);
                views[1].push_back(s->width_m);
            }
        }
        if (views[0].empty()) continue;
        ++out[c].objects;  // each object counts once: the median of its good views
        for (std::size_t k = 0; k < 2; ++k)
            sizes[c][k].push_back(quantile_in_place(views[k], 0.5));
    }
    for (std::size_t c = 0; c < core::kNumClasses; ++c) {
        out[c].prior = completion::with_spreads(table[c]);
        if (!table[c].valid() || out[c].objects == 0) continue;
        out[c].learned = true;
        completion::SizePrior& p = out[c].prior;
        learn_dimension(sizes[c][0], config.min_objects, p.length_m, p.length_sd_m);
        learn_dimension(sizes[c][1], config.min_objects, p.width_m, p.width_sd_m);
        // The height stays the table's: within max_range_m a 32-beam sensor's beams are up to
        // 0.7 m apart, so the highest return under-reads the top by up to that (measured on
        // the nuScenes sample: learned heights came out 0.2-0.9 m low); heights come from the
        // beam intervals and this prior instead (height.hpp).
    }
    return out;
}

}  // namespace zopp::boxes
