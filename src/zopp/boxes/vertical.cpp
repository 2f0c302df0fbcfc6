// SPDX-License-Identifier: MIT
#include "zopp/boxes/vertical.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zopp/boxes/beam_floor.hpp"
#include "zopp/boxes/beams.hpp"

namespace zopp::boxes::detail {

GroundEvidence ground_near(const FrameContext& frame,
                           const Eigen::Vector2d& center_vehicle,
                           std::span<const Eigen::Vector3d> points_vehicle,
                           const BoxesConfig& config) {
    GroundEvidence e;
    if (frame.ground.empty()) return e;
    e.ground = frame.ground.ground_height_m(center_vehicle.x(), center_vehicle.y());
    e.evidence_radius_m = frame.ground.evidence_radius_m(center_vehicle.x(), center_vehicle.y());
    e.ground_sd_m = frame.ground.height_sd_m(center_vehicle.x(), center_vehicle.y());
    if (points_vehicle.empty()) return e;
    const Eigen::Vector3d* low = &points_vehicle[0];
    for (const Eigen::Vector3d& p : points_vehicle)
        if (p.z() < low->z()) low = &p;
    e.beam_floor_z = beam_floor_z(*low, frame.lidars, config.beams.gap_rad);
    return e;
}

double box_bottom(double z_min,
                  double z_max,
                  const GroundEvidence& evidence,
                  double prior_height_m,
                  const BoxesConfig& config) {
    if (!evidence.ground) return z_min;
    const double ground = *evidence.ground;
    const bool on_ground = z_min - ground <= config.ground_snap_m ||
                           (prior_height_m > 0.0 && z_max - ground <= 1.5 * prior_height_m);
    if (!on_ground) return z_min;
    const double floor = evidence.beam_floor_z - config.body_clearance_m;
    // A ground below the floor would have let the beam below reach the object's body: something
    // nearer (another object, a crest) stopped that beam, hiding the lower part; the floor then
    // says nothing and the ground decides, as without beams.
    const bool unseen = evidence.evidence_radius_m > config.ground.seen_radius_m;
    if (config.bottom_beam_interval && unseen && std::isfinite(floor) && floor < z_min &&
        ground >= floor) {
        // The beams bound the bottom to [floor, z_min], with equal likelihood inside (the lowest
        // return falls anywhere on the lower body); the ground model's height is a prior whose
        // spread grows with its fit's residual and the distance it was carried (PlaneSpread).
        return truncated_normal_mean(ground, evidence.ground_sd_m, floor, z_min);
    }
    return std::min(z_min, ground);
}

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
        const double gap = config.beams.gap_rad;
        const BeamCeiling c = beam_ceiling(*top, points_vehicle, frame.lidars, config.beams);
        if (std::isfinite(c.passed_z)) h.at_most_m = std::max(h.at_least_m, c.passed_z - bottom_z);
        if (std::isfinite(c.silent_z)) {
            h.silent_at_most_m = std::max(h.at_least_m, c.silent_z - bottom_z);
            // The likelihood ratio of "silent" above the beam (hit, sent nothing back) to below
            // it (passed over, nothing behind): heights above are no likelier than below.
            h.silent_weight =
                std::min(1.0, silent_share(points_vehicle, frame.lidars, gap) / c.beside_silent);
        }
    } else if (points_vehicle.size() >= config.min_fit_points) {
        h.at_most_m = h.at_least_m;
    }
    return h;
}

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
    // Each view's silent beam (height.hpp). The views of one object are not independent (a
    // dark car sends nothing back in every frame): together they weigh as much as one view.
    std::vector<HeightStep> steps;
    for (const HeightInterval& v : views)
        if (std::isfinite(v.silent_at_most_m))
            steps.push_back({v.silent_at_most_m, v.silent_weight});
    for (HeightStep& s : steps)
        s.factor = std::pow(s.factor, 1.0 / static_cast<double>(steps.size()));
    return std::max(config.min_size_m, expected_height(i.at_least_m, i.at_most_m, steps, prior));
}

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
        const GroundEvidence g = ground_near(f, c_v.head<2>(), of.points, config);
        const double bottom = box_bottom(z_min, z_max, g, prior_height_m, config);
        v.bottom_vehicle.push_back(bottom);
        v.grounded.push_back(g.ground.has_value() ? 1 : 0);
        views.push_back(view_height(of.points, bottom, f, config));
        world_bottoms.push_back(
            (f.T_world_vehicle * Eigen::Vector3d(c_v.x(), c_v.y(), bottom)).z());
    }
    v.height = object_height(views, track.class_id, config, counts);
    v.bottom_world = quantile(world_bottoms, 0.5);
    return v;
}

}  // namespace zopp::boxes::detail
