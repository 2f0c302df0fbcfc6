// SPDX-License-Identifier: MIT
#include "zopp/boxes/motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "zopp/boxes/fps.hpp"
#include "zopp/boxes/lshape.hpp"
#include "zopp/boxes/quantile.hpp"

namespace zopp::boxes {

namespace {

// One symmetric, trimmed ICP step: nearest neighbours from b + t into a and from a into b + t;
// pairs within max_pair count; the closest `keep` share of them (trimmed ICP: the parts one
// view sees and the other does not pair badly) give the mean offset a - (b + t) and the mean
// squared distance. Returns the number of pairs within max_pair.
std::size_t pair_step(const std::vector<Eigen::Vector3d>& a,
                      const std::vector<Eigen::Vector3d>& b,
                      const Eigen::Vector3d& t,
                      double max_pair_m,
                      double keep,
                      std::vector<std::pair<double, Eigen::Vector3d>>& pairs,
                      Eigen::Vector3d& mean_offset,
                      double& mean_sq) {
    const double max_sq = max_pair_m * max_pair_m;
    pairs.clear();
    const auto nearest = [&](const Eigen::Vector3d& q, const std::vector<Eigen::Vector3d>& set,
                             const Eigen::Vector3d& shift) {
        double best = std::numeric_limits<double>::infinity();
        Eigen::Vector3d nn = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& p0 : set) {
            const Eigen::Vector3d p = p0 + shift;
            const double d = (p - q).squaredNorm();
            if (d < best) {
                best = d;
                nn = p;
            }
        }
        return std::pair<double, Eigen::Vector3d>(best, nn);
    };
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& q0 : b) {
        const Eigen::Vector3d q = q0 + t;
        const auto [d, nn] = nearest(q, a, zero);
        if (d <= max_sq) pairs.emplace_back(d, nn - q);
    }
    for (const Eigen::Vector3d& p : a) {
        const auto [d, nn] = nearest(p, b, t);
        if (d <= max_sq) pairs.emplace_back(d, p - nn);
    }
    mean_offset.setZero();
    mean_sq = 0.0;
    if (pairs.empty()) return 0;
    std::sort(pairs.begin(), pairs.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    const std::size_t kept = std::max<std::size_t>(
        1, static_cast<std::size_t>(keep * static_cast<double>(pairs.size())));
    for (std::size_t i = 0; i < kept; ++i) {
        mean_offset += pairs[i].second;
        mean_sq += pairs[i].first;
    }
    mean_offset /= static_cast<double>(kept);
    mean_sq /= static_cast<double>(kept);
    return pairs.size();
}

// The translation t minimising the distance of (b - t) to a, i.e. b moved by t since a.
// Tried from zero motion and from the centroid difference; the start with more pairs (then the
// lower residual) wins.
Eigen::Vector3d icp_translation(const std::vector<Eigen::Vector3d>& a,
                                const std::vector<Eigen::Vector3d>& b,
                                const MotionConfig& config) {
    Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
    for (const auto& p : a)
        ca += p;
    for (const auto& p : b)
        cb += p;
    ca /= static_cast<double>(a.size());
    cb /= static_cast<double>(b.size());
    Eigen::Vector3d best_t = Eigen::Vector3d::Zero();
    std::vector<std::pair<double, Eigen::Vector3d>> scratch;
    std::size_t best_pairs = 0;
    double best_sq = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& start :
         {Eigen::Vector3d(Eigen::Vector3d::Zero()), Eigen::Vector3d(cb - ca)}) {
        // Align b - t onto a: the correction moves -t toward the pairs' offset.
        Eigen::Vector3d minus_t = -start;
        std::size_t pairs = 0;
        double sq = 0.0;
        Eigen::Vector3d offset;
        for (std::size_t it = 0; it < config.icp_iterations; ++it) {
            pairs = pair_step(a, b, minus_t, config.icp_max_pair_m, config.icp_keep_fraction,
                              scratch, offset, sq);
            if (pairs == 0) break;
            minus_t += offset;
            if (offset.norm() < 1e-4) break;
        }
        pairs = pair_step(a, b, minus_t, config.icp_max_pair_m, config.icp_keep_fraction, scratch,
                          offset, sq);
        // The zero-motion start is tried first and kept unless the centroid start explains
        // clearly more points: on a flat face (a parked car's side) ICP can slide along the
        // face, and the centroid difference of two partial views is exactly such a slide.
        const bool first = best_pairs == 0;
        const bool clearly_better =
            static_cast<double>(pairs) > 1.25 * static_cast<double>(best_pairs) ||
            (static_cast<double>(pairs) >= 0.9 * static_cast<double>(best_pairs) &&
             sq < 0.25 * best_sq);
        const bool enough = 2 * pairs >= a.size() + b.size();
        if (enough && (first || clearly_better)) {
            best_pairs = pairs;
            best_sq = sq;
            best_t = -minus_t;
        }
    }
    best_t.z() = 0.0;  // upright motion only
    return best_t;
}

// The weighted q-quantile of values (weights > 0): the smallest value whose cumulative weight
// reaches q of the total. Reorders the pairs.
double weighted_quantile(std::vector<std::pair<double, double>>& v, double q) {
    std::sort(v.begin(), v.end());
    double total = 0.0;
    for (const auto& [x, w] : v)
        total += w;
    double sum = 0.0;
    for (const auto& [x, w] : v) {
        sum += w;
        if (sum >= q * total) return x;
    }
    return v.back().first;
}

// The smear of motion.hpp: on each axis of the aggregate's minimum-area rectangle, the
// aggregate's 1%-99% extent less the largest one-frame extent; the larger of the two. Each view
// weighs the same once it has `full_weight_points` returns (fewer: in proportion): where the
// object is in a view does not depend on how many returns it has, and a car that drives off
// after 30 parked frames has 20 times fewer returns in its far moving frames than in its near
// parked ones, which a per-point quantile trims away (synthetic seed 9, nuScenes seq11).
double smear_of(std::span<const std::vector<Eigen::Vector3d>> frames,
                std::size_t full_weight_points) {
    std::vector<Eigen::Vector2d> bev;
    for (const auto& f : frames)
        for (const Eigen::Vector3d& p : f)
            bev.push_back(p.head<2>());
    if (bev.size() < 2) return 0.0;
    // The rectangle's yaw from a stride sample: an aggregate can hold 10^5 points.
    constexpr std::size_t kMaxFitPoints = 4096;
    std::vector<Eigen::Vector2d> sample;
    const std::size_t stride = (bev.size() + kMaxFitPoints - 1) / kMaxFitPoints;
    for (std::size_t i = 0; i < bev.size(); i += stride)
        sample.push_back(bev[i]);
    LShapeConfig area;
    area.criterion = LShapeCriterion::kArea;
    const double yaw = fit_lshape(sample, area)->yaw_rad;
    double smear = 0.0;
    std::vector<std::pair<double, double>> along;
    const double full = static_cast<double>(std::max<std::size_t>(1, full_weight_points));
    for (const Eigen::Vector2d& axis : {Eigen::Vector2d(std::cos(yaw), std::sin(yaw)),
                                        Eigen::Vector2d(-std::sin(yaw), std::cos(yaw))}) {
        along.clear();
        double largest_frame = 0.0;
        for (const auto& f : frames) {
            if (f.empty()) continue;
            const double n = static_cast<double>(f.size());
            const double w = std::min(1.0, n / full) / n;
            double lo = std::numeric_limits<double>::infinity();
            double hi = -lo;
            for (const Eigen::Vector3d& p : f) {
                const double a = axis.dot(p.head<2>());
                lo = std::min(lo, a);
                hi = std::max(hi, a);
                along.emplace_back(a, w);
            }
            largest_frame = std::max(largest_frame, hi - lo);
        }
        const double lo = weighted_quantile(along, 0.01);
        const double hi = weighted_quantile(along, 0.99);
        smear = std::max(smear, hi - lo - largest_frame);
    }
    return smear;
}

}  // namespace

MotionEstimate classify_motion(std::span<const std::vector<Eigen::Vector3d>> frames,
                               double view_slide_m,
                               const MotionConfig& config) {
    MotionEstimate out;
    std::vector<std::vector<Eigen::Vector3d>> sampled;
    std::vector<Eigen::Vector2d> centroids;
    std::vector<double> scratch;
    std::vector<std::size_t> sampled_frame;  // the input frame of each sampled entry
    out.step_m.assign(frames.size(),
                      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
    out.step_from_frame.assign(frames.size(), 0);
    std::size_t observed = 0;
    for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        const auto& f = frames[fi];
        if (f.empty()) continue;
        ++observed;
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const Eigen::Vector3d& p : f)
            c += p.head<2>();
        centroids.push_back(c / static_cast<double>(f.size()));
        // Frames with too few points give no reliable alignment: left out of the chain.
        if (f.size() < config.icp_min_points) continue;
        std::vector<Eigen::Vector3d> s;
        for (const std::size_t i : farthest_point_sampling(f, config.icp_points, scratch))
            s.push_back(f[i]);
        sampled.push_back(std::move(s));
        sampled_frame.push_back(fi);
    }
    if (observed <= 1) {
        out.single_frame = true;
        return out;
    }
    if (sampled.size() >= 2) {
        // Steps between consecutive reliable frames, median-filtered over
        // +-step_median_half_window steps: one bad alignment (two views with little in common,
        // typically across an occlusion gap) is a lone jump, while an object's own motion is
        // consistent over frames. (Steps, not velocities: a wrong jump across a gap has a
        // plausible velocity.)
        const std::size_t m = sampled.size() - 1;
        std::vector<Eigen::Vector2d> velocity(m);
        for (std::size_t j = 1; j < sampled.size(); ++j) {
            velocity[j - 1] = icp_translation(sampled[j - 1], sampled[j], config).head<2>();
        }
        const std::size_t h = config.step_median_half_window;
        std::vector<double> vx, vy;
        Eigen::Vector2d path = Eigen::Vector2d::Zero();
        for (std::size_t j = 0; j < m; ++j) {
            vx.clear();
            vy.clear();
            for (std::size_t k = j >= h ? j - h : 0; k <= std::min(m - 1, j + h); ++k) {
                vx.push_back(velocity[k].x());
                vy.push_back(velocity[k].y());
            }
            const auto median = [](std::vector<double>& v) {
                const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
                std::nth_element(v.begin(), mid, v.end());
                return *mid;
            };
            const Eigen::Vector2d step(median(vx), median(vy));
            out.step_m[sampled_frame[j + 1]] = step;
            out.step_from_frame[sampled_frame[j + 1]] = sampled_frame[j];
            path += step;
            out.displacement_m = std::max(out.displacement_m, path.norm());
        }
    } else {
        // Sparse tracks: the centroids' path, less the slide a change of view can cause.
        out.sparse = true;
        for (const Eigen::Vector2d& c : centroids)
            out.displacement_m = std::max(out.displacement_m, (c - centroids.front()).norm());
        out.displacement_m = std::max(0.0, out.displacement_m - view_slide_m);
    }
    out.smear_m = smear_of(frames, config.icp_min_points);
    const bool moved = out.displacement_m > config.static_max_displacement_m;
    const bool smeared =
        config.static_max_smear_m <= 0.0 || out.smear_m > config.static_max_smear_m;
    out.state = moved && smeared ? core::MotionState::kDynamic : core::MotionState::kStatic;
    return out;
}

}  // namespace zopp::boxes
