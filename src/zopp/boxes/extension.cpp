// SPDX-License-Identifier: MIT
#include "zopp/boxes/extension.hpp"

#include <algorithm>
#include <limits>

namespace zopp::boxes::detail {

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

std::optional<Located> locate_on_returns(const core::Box3& predicted_world,
                                         const FrameContext& f,
                                         bool centred,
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
    const Eigen::Vector2d local =
        centred ? Eigen::Vector2d(0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y))
                : Eigen::Vector2d(place_on_faces(lo_x, hi_x, sensor.x(), box_v.size.x()),
                                  place_on_faces(lo_y, hi_y, sensor.y(), box_v.size.y()));
    located_v.center.head<2>() = from_local(local, c0, yaw);
    const std::size_t returns = returns_in_box(located_v, f, config);
    if (returns < min_returns) return std::nullopt;
    return Located{core::transform_box(f.T_world_vehicle, located_v), returns};
}

void extend_dynamic(const TrackPoints& track,
                    const SmoothedTrajectory& smooth,
                    const std::vector<core::Box3>& world_boxes,
                    std::span<const FrameContext> frames,
                    const BoxesConfig& config,
                    Scratch& s,
                    TrackOut& out) {
    const std::size_t n = track.frames.size();
    if (n < 2 || world_boxes.size() != n) return;
    const bool centred = body_centred(track.class_id);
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
            const std::optional<Located> l = locate_on_returns(predicted, f, centred, config, s);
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
            if (const std::optional<Located> l =
                    locate_on_returns(predicted, f, centred, config, s))
                emit(*l, fi);
        }
    }
    std::sort(out.track.boxes.begin(), out.track.boxes.end(),
              [](const core::TrackBox& a, const core::TrackBox& b) { return a.frame < b.frame; });
}

}  // namespace zopp::boxes::detail
