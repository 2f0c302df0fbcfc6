// SPDX-License-Identifier: MIT
#include "zopp/boxes/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "zopp/core/union_find.hpp"
namespace zopp::boxes::detail {

namespace {

// s.cells holds each point's cell: the points of the largest 8-connected group of cells.
void keep_largest_group(const std::vector<Eigen::Vector3d>& points,
                        std::vector<Eigen::Vector3d>& out,
                        Scratch& s) {
    const auto& cells = s.cells;
    auto& unique = s.unique_cells;
    unique = cells;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    std::vector<std::size_t> parent(unique.size());
    for (std::size_t i = 0; i < parent.size(); ++i)
        parent[i] = i;
    for (std::size_t i = 0; i < unique.size(); ++i) {
        for (long dx = -1; dx <= 1; ++dx) {
            for (long dy = -1; dy <= 1; ++dy) {
                const std::pair<long, long> n(unique[i].first + dx, unique[i].second + dy);
                const auto it = std::lower_bound(unique.begin(), unique.end(), n);
                if (it == unique.end() || *it != n) continue;
                core::link_roots(
                    parent, core::find_root(parent, i),
                    core::find_root(parent, static_cast<std::size_t>(it - unique.begin())));
            }
        }
    }
    std::vector<std::size_t> count(unique.size(), 0);
    std::vector<std::size_t> root_of_point(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        const auto it = std::lower_bound(unique.begin(), unique.end(), cells[k]);
        root_of_point[k] = core::find_root(parent, static_cast<std::size_t>(it - unique.begin()));
        ++count[root_of_point[k]];
    }
    std::size_t best = 0;
    for (std::size_t r = 0; r < count.size(); ++r)
        if (count[r] > count[best]) best = r;
    for (std::size_t k = 0; k < points.size(); ++k)
        if (root_of_point[k] == best) out.push_back(points[k]);
}

}  // namespace

void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s) {
    out.clear();
    if (points.size() < 5 || gap_m <= 0.0) {
        out = points;
        return;
    }
    s.cells.clear();
    for (const Eigen::Vector3d& p : points)
        s.cells.emplace_back(static_cast<long>(std::floor(p.x() / gap_m)),
                             static_cast<long>(std::floor(p.y() / gap_m)));
    keep_largest_group(points, out, s);
}

void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     const Eigen::Vector2d& sensor_xy,
                     double along_gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector3d& p : points)
        mean += p.head<2>();
    const Eigen::Vector2d ray =
        mean / static_cast<double>(std::max<std::size_t>(points.size(), 1)) - sensor_xy;
    if (along_gap_m <= gap_m || points.size() < 5 || gap_m <= 0.0 || ray.norm() <= 0.0) {
        largest_cluster(points, gap_m, out, s);
        return;
    }
    out.clear();
    const Eigen::Vector2d u = ray.normalized(), v(-u.y(), u.x());
    s.cells.clear();
    for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector2d d = p.head<2>() - sensor_xy;
        s.cells.emplace_back(static_cast<long>(std::floor(d.dot(u) / along_gap_m)),
                             static_cast<long>(std::floor(d.dot(v) / gap_m)));
    }
    keep_largest_group(points, out, s);
}

double beam_step_rad(const Eigen::Vector3d& point_vehicle, std::span<const LidarBeams> lidars) {
    double step = std::numeric_limits<double>::infinity();
    for (const LidarBeams& l : lidars) {
        const std::vector<double>& e = l.elevations_rad;
        if (e.size() < 2) continue;
        const Eigen::Vector3d q = l.T_vehicle_lidar.inverse() * point_vehicle;
        const double el = std::atan2(q.z(), q.head<2>().norm());
        // The first beam above el, kept inside [1, n - 1] so that [b - 1, b] is a gap of the fan.
        const auto n = static_cast<std::ptrdiff_t>(e.size());
        const std::ptrdiff_t b = std::clamp<std::ptrdiff_t>(
            std::upper_bound(e.begin(), e.end(), el) - e.begin(), 1, n - 1);
        step = std::min(step, e[static_cast<std::size_t>(b)] - e[static_cast<std::size_t>(b - 1)]);
    }
    return std::isfinite(step) ? step : 0.0;
}

double along_ray_gap_m(
    double range_m, double beam_step_rad, double gap_m, double face_angle_rad, double hidden_m) {
    if (face_angle_rad <= 0.0 || beam_step_rad <= 0.0) return gap_m;
    const double beams_m = range_m * beam_step_rad / std::tan(face_angle_rad);
    return std::max(gap_m, hidden_m > 0.0 ? std::min(beams_m, hidden_m) : beams_m);
}

TrackPoints clustered(const TrackPoints& track,
                      std::span<const FrameContext> frames,
                      const BoxesConfig& config,
                      BoxesCounts& counts) {
    Scratch s;
    TrackPoints kept;
    kept.id = track.id;
    kept.class_id = track.class_id;
    const completion::SizePrior& prior = config.priors[static_cast<std::size_t>(track.class_id)];
    const double hidden_m = prior.valid() ? config.cluster_hidden_fraction * prior.length_m : 0.0;
    for (const ObjectFrame& f : track.frames) {
        if (f.points.empty() || f.frame >= frames.size()) continue;
        const FrameContext& fc = frames[f.frame];
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& p : f.points)
            mean += p;
        mean /= static_cast<double>(f.points.size());
        const double range_m = (mean - fc.sensor_vehicle).head<2>().norm();
        const double along_m =
            along_ray_gap_m(range_m, beam_step_rad(mean, fc.lidars), config.cluster_gap_m,
                            config.cluster_face_angle_rad, hidden_m);
        ObjectFrame g;
        g.frame = f.frame;
        largest_cluster(f.points, config.cluster_gap_m, fc.sensor_vehicle.head<2>(), along_m,
                        g.points, s);
        counts.outlier_points += f.points.size() - g.points.size();
        if (!g.points.empty()) kept.frames.push_back(std::move(g));
    }
    return kept;
}

}  // namespace zopp::boxes::detail
