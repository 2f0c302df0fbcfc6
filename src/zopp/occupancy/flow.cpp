// SPDX-License-Identifier: MIT
#include "zopp/occupancy/flow.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "zopp/core/taxonomy.hpp"

namespace zopp::occupancy::detail {
namespace {

// Every vehicle's boxes (moving or not) per frame.
void add_fill_boxes(const std::vector<core::Track>& tracks, TrackLayout& layout) {
    for (const core::Track& track : tracks) {
        if (core::detection_group(track.class_id) != "vehicle") continue;
        for (const core::TrackBox& b : track.boxes) {
            if (b.frame >= layout.fill_boxes_by_frame.size()) continue;  // reported for moving
            layout.fill_boxes_by_frame[b.frame].push_back(
                {b.box, static_cast<std::uint8_t>(track.class_id), -1});
        }
    }
}

// Velocity over the ground of each box of a track: central differences of the world-frame box
// centres, one-sided at the ends of the track.
std::vector<Eigen::Vector2d> box_velocities(const std::vector<core::FramePose>& poses,
                                            const core::Track& track) {
    std::vector<Eigen::Vector3d> centers_world;
    std::vector<double> times;
    for (const core::TrackBox& b : track.boxes) {
        if (b.frame >= poses.size())
            throw std::invalid_argument("track " + std::to_string(track.id) + ": box of frame " +
                                        std::to_string(b.frame) + " beyond the sequence");
        centers_world.push_back(poses[b.frame].T_world_vehicle * b.box.center);
        times.push_back(poses[b.frame].timestamp_s);
    }
    const std::size_t n = track.boxes.size();
    std::vector<Eigen::Vector2d> velocities(n, Eigen::Vector2d::Zero());
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t lo = k > 0 ? k - 1 : k;
        const std::size_t hi = k + 1 < n ? k + 1 : k;
        const double dt = times[hi] - times[lo];
        if (hi != lo && dt > 0.0)
            velocities[k] = (centers_world[hi] - centers_world[lo]).head<2>() / dt;
    }
    return velocities;
}

void add_moving_track(const std::vector<core::FramePose>& poses,
                      const core::Track& track,
                      TrackLayout& layout) {
    if (layout.moving.size() >= 65535) throw std::invalid_argument("more than 65535 moving tracks");
    layout.moving.push_back({track.class_id, {}});
    layout.moving_ids.push_back(track.id);
    const auto map = static_cast<std::uint32_t>(layout.moving.size());
    const std::vector<Eigen::Vector2d> velocities = box_velocities(poses, track);
    for (std::size_t k = 0; k < track.boxes.size(); ++k) {
        const core::TrackBox& b = track.boxes[k];
        std::vector<FrameBox>& boxes = layout.boxes_by_frame[b.frame];
        boxes.push_back({map, b.box, b.box.pose().inverse(), velocities[k]});
        for (FillBox& fill : layout.fill_boxes_by_frame[b.frame]) {
            if (fill.moving_box < 0 && fill.box.center == b.box.center &&
                fill.box.heading_rad == b.box.heading_rad)
                fill.moving_box = static_cast<std::int32_t>(boxes.size() - 1);
        }
    }
}

}  // namespace

TrackLayout lay_out_tracks(const std::vector<core::FramePose>& poses,
                           const std::vector<core::Track>& tracks) {
    TrackLayout layout;
    layout.boxes_by_frame.resize(poses.size());
    layout.fill_boxes_by_frame.resize(poses.size());
    add_fill_boxes(tracks, layout);
    for (const core::Track& track : tracks) {
        if (track.motion == core::MotionState::kDynamic && !track.boxes.empty())
            add_moving_track(poses, track, layout);
    }
    std::sort(layout.moving_ids.begin(), layout.moving_ids.end());
    return layout;
}

std::vector<Eigen::Vector2f> box_flows(const std::vector<FrameBox>& boxes,
                                       const core::SE3& T_vehicle_world) {
    std::vector<Eigen::Vector2f> flows(boxes.size());
    for (std::size_t b = 0; b < boxes.size(); ++b) {
        const Eigen::Vector2d& v_world = boxes[b].velocity_world_mps;
        const Eigen::Vector3d v =
            T_vehicle_world.rotation() * Eigen::Vector3d(v_world.x(), v_world.y(), 0.0);
        flows[b] = v.head<2>().cast<float>();
    }
    return flows;
}

}  // namespace zopp::occupancy::detail
