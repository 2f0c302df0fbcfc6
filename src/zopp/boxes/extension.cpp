// SPDX-License-Identifier: MIT
#include "zopp/boxes/extension.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace zopp::boxes::detail {

double extension_floor_m(const core::Box3& box_vehicle, const BoxesConfig& config) {
    return box_vehicle.center.z() - 0.5 * box_vehicle.size.z() + config.extend_clearance_m;
}
std::size_t returns_in_box(const core::Box3& box_vehicle,
                           const ObstacleIndex& returns,
                           const BoxesConfig& config) {
    return returns.count_in_box(box_vehicle, extension_floor_m(box_vehicle, config),
                                config.extend_margin_m);
}
std::size_t extension_min_returns(const BoxesConfig& config) {
    return std::max<std::size_t>(1, config.extend_min_points);
}

std::optional<Located> locate_on_returns(const core::Box3& predicted_world,
                                         const FrameContext& f,
                                         const ObstacleIndex& returns,
                                         bool centred,
                                         const BoxesConfig& config,
                                         Scratch& s) {
    const std::size_t min_returns = extension_min_returns(config);
    const core::Box3 box_v = core::transform_box(f.T_world_vehicle.inverse(), predicted_world);
    s.local.clear();
    returns.collect_in_box(box_v, extension_floor_m(box_v, config), config.dynamic_search_margin_m,
                           s.local);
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
    const std::size_t in_box = returns_in_box(located_v, returns, config);
    if (in_box < min_returns) return std::nullopt;
    return Located{core::transform_box(f.T_world_vehicle, located_v), in_box};
}

void plan_static_extension(const TrackPoints& track,
                           const core::Box3& box_world,
                           double score,
                           const BoxesConfig& config,
                           TrackOut& out) {
    if (!config.static_extend) return;
    ExtensionPlan& p = out.extension;
    p.kind = ExtensionPlan::Kind::kStatic;
    for (const ObjectFrame& of : track.frames)
        p.observed.push_back(of.frame);
    p.static_box_world = box_world;
    p.static_score = score;
}

void plan_dynamic_extension(const TrackPoints& track,
                            const SmoothedTrajectory& smooth,
                            const std::vector<core::Box3>& world_boxes,
                            std::span<const FrameContext> frames,
                            const BoxesConfig& config,
                            TrackOut& out) {
    const std::size_t n = track.frames.size();
    if (config.dynamic_extend_frames == 0 || n < 2 || world_boxes.size() != n) return;
    ExtensionPlan& p = out.extension;
    p.kind = ExtensionPlan::Kind::kDynamic;
    for (const ObjectFrame& of : track.frames)
        p.observed.push_back(of.frame);
    p.world_boxes = world_boxes;
    p.first_velocity_mps = smooth.velocity_mps[0];
    p.centred = body_centred(track.class_id);
    p.forward.last = world_boxes[n - 1];
    p.forward.t_last_s = frames[p.observed[n - 1]].timestamp_s;
    p.forward.velocity_mps = smooth.velocity_mps[n - 1];
}

const ObstacleIndex& ReturnsWindow::at(std::size_t frame) const {
    if (frame < first || frame - first >= index.size())
        throw std::logic_error("boxes extension: frame " + std::to_string(frame) +
                               " is outside the window of returns held");
    return *index[frame - first];
}

std::size_t extension_window_frames(const BoxesConfig& config) {
    return config.dynamic_extend_frames;
}

namespace {

// A dynamic extension's box (ranked below the observed boxes: the position comes from a
// prediction).
void emit_extended(const Located& l,
                   std::size_t fi,
                   std::span<const FrameContext> frames,
                   const BoxesConfig& config,
                   TrackOut& out) {
    ++out.counts.extended_boxes;
    const double score = score_of(l.returns, out.extension.observed.size(), config);
    emit_world_box(out, l.box_world, frames[fi], fi, l.returns,
                   config.dynamic_extend_score * score);
}

// The chain before the first observation, run backwards from it in one go (its frames are in
// the window once the frame just before the first observation has arrived).
void extend_backward(std::span<const FrameContext> frames,
                     const ReturnsWindow& window,
                     const BoxesConfig& config,
                     Scratch& s,
                     TrackOut& out) {
    const ExtensionPlan& p = out.extension;
    const std::size_t f_end = p.observed.front();
    core::Box3 last = p.world_boxes.front();
    double t_last = frames[f_end].timestamp_s;
    std::size_t misses = 0;
    for (std::size_t k = 1; k <= config.dynamic_extend_frames && k <= f_end; ++k) {
        const std::size_t fi = f_end - k;
        const ObstacleIndex& returns = window.at(fi);
        if (returns.empty()) break;
        const FrameContext& f = frames[fi];
        core::Box3 predicted = last;
        predicted.center.head<2>() += p.first_velocity_mps * (f.timestamp_s - t_last);
        const std::optional<Located> l =
            locate_on_returns(predicted, f, returns, p.centred, config, s);
        if (!l) {
            if (++misses >= 2) break;
            continue;
        }
        misses = 0;
        emit_extended(*l, fi, frames, config, out);
        last = l->box_world;
        t_last = f.timestamp_s;
    }
}

// One step of the chain after the last observation, into frame fi (the next one).
void extend_forward(std::size_t fi,
                    std::span<const FrameContext> frames,
                    const ObstacleIndex& returns,
                    const BoxesConfig& config,
                    Scratch& s,
                    TrackOut& out) {
    ExtensionPlan::Chain& c = out.extension.forward;
    if (c.done) return;
    if (fi - out.extension.observed.back() > config.dynamic_extend_frames || returns.empty()) {
        c.done = true;
        return;
    }
    const FrameContext& f = frames[fi];
    core::Box3 predicted = c.last;
    predicted.center.head<2>() += c.velocity_mps * (f.timestamp_s - c.t_last_s);
    const std::optional<Located> l =
        locate_on_returns(predicted, f, returns, out.extension.centred, config, s);
    if (!l) {
        if (++c.misses >= 2) c.done = true;
        return;
    }
    c.misses = 0;
    emit_extended(*l, fi, frames, config, out);
    c.last = l->box_world;
    c.t_last_s = f.timestamp_s;
}

// Frame fi inside the gap between observations j and j + 1: the box interpolated between them.
void extend_gap(std::size_t j,
                std::size_t fi,
                std::span<const FrameContext> frames,
                const ObstacleIndex& returns,
                const BoxesConfig& config,
                Scratch& s,
                TrackOut& out) {
    const ExtensionPlan& p = out.extension;
    const double ta = frames[p.observed[j]].timestamp_s;
    const double tb = frames[p.observed[j + 1]].timestamp_s;
    if (!(tb > ta) || returns.empty()) return;
    const double w = (frames[fi].timestamp_s - ta) / (tb - ta);
    core::Box3 predicted = p.world_boxes[j];
    predicted.center = (1.0 - w) * p.world_boxes[j].center + w * p.world_boxes[j + 1].center;
    if (const std::optional<Located> l =
            locate_on_returns(predicted, frames[fi], returns, p.centred, config, s))
        emit_extended(*l, fi, frames, config, out);
}

// The static box in frame fi (not observed): kept where the frame's returns fill it.
void extend_static(std::size_t fi,
                   std::span<const FrameContext> frames,
                   const ObstacleIndex& returns,
                   const BoxesConfig& config,
                   TrackOut& out) {
    if (returns.empty()) return;
    const ExtensionPlan& p = out.extension;
    const core::Box3 box_v =
        core::transform_box(frames[fi].T_world_vehicle.inverse(), p.static_box_world);
    const std::size_t in_box = returns_in_box(box_v, returns, config);
    if (in_box < extension_min_returns(config)) return;
    ++out.counts.extended_boxes;
    emit_world_box(out, p.static_box_world, frames[fi], fi, in_box, p.static_score);
}

// An observed frame of a dynamic track scores at least what an extension box on the same
// returns would (emit_extended): an observed box stands on the track's own labelled points, an
// extension's only on the returns near a prediction. Scored on its labelled points alone, a
// frame where lift kept 3 of a pedestrian's returns ranked below the interpolated box of a
// frame where lift kept none (docs/lift.md, "Session 8"). Box j of the track is observation j
// until sort_boxes runs.
void raise_observed_score(std::size_t j,
                          std::size_t fi,
                          std::span<const FrameContext> frames,
                          const ObstacleIndex& returns,
                          const BoxesConfig& config,
                          TrackOut& out) {
    if (j >= out.track.boxes.size() || out.track.boxes[j].frame != fi || returns.empty()) return;
    core::TrackBox& tb = out.track.boxes[j];
    const core::Box3 box_v =
        core::transform_box(frames[fi].T_world_vehicle.inverse(), out.extension.world_boxes[j]);
    const std::size_t in_box = returns_in_box(box_v, returns, config);
    tb.score = std::max(tb.score, config.dynamic_extend_score *
                                      score_of(in_box, out.extension.observed.size(), config));
}

}  // namespace

void extend_into(std::span<const FrameContext> frames,
                 const ReturnsWindow& window,
                 std::size_t first,
                 std::size_t last,
                 const BoxesConfig& config,
                 Scratch& s,
                 TrackOut& out) {
    const ExtensionPlan& p = out.extension;
    if (p.kind == ExtensionPlan::Kind::kNone || p.observed.empty()) return;
    const bool dynamic = p.kind == ExtensionPlan::Kind::kDynamic;
    // The next observed frame at or after fi.
    auto next = std::lower_bound(p.observed.begin(), p.observed.end(), first);
    for (std::size_t fi = first; fi < last; ++fi) {
        while (next != p.observed.end() && *next < fi)
            ++next;
        if (next != p.observed.end() && *next == fi) {  // observed: boxed already
            if (dynamic && config.observed_score_floor)
                raise_observed_score(static_cast<std::size_t>(next - p.observed.begin()), fi,
                                     frames, window.at(fi), config, out);
            continue;
        }
        if (!dynamic) {
            extend_static(fi, frames, window.at(fi), config, out);
        } else if (next == p.observed.end()) {
            extend_forward(fi, frames, window.at(fi), config, s, out);
        } else if (next != p.observed.begin()) {
            const auto j = static_cast<std::size_t>(next - p.observed.begin()) - 1;
            extend_gap(j, fi, frames, window.at(fi), config, s, out);
        } else if (fi + 1 == p.observed.front()) {
            extend_backward(frames, window, config, s, out);
        }
    }
}

void sort_boxes(TrackOut& out) {
    std::stable_sort(
        out.track.boxes.begin(), out.track.boxes.end(),
        [](const core::TrackBox& a, const core::TrackBox& b) { return a.frame < b.frame; });
}

}  // namespace zopp::boxes::detail
