// SPDX-License-Identifier: MIT
#include "zopp/boxes/track_out.hpp"

#include <algorithm>
#include <cmath>

#include "zopp/boxes/fit.hpp"

namespace zopp::boxes::detail {

void emit_world_box(TrackOut& out,
                    const core::Box3& box_world,
                    const FrameContext& frame,
                    std::size_t frame_index,
                    std::size_t num_points,
                    double score) {
    core::TrackBox tb;
    tb.frame = frame_index;
    tb.box = core::transform_box(frame.T_world_vehicle.inverse(), box_world);
    tb.score = score;
    tb.num_points = static_cast<std::uint32_t>(num_points);
    out.track.boxes.push_back(tb);
}

double score_of(std::size_t points, std::size_t frames, const BoxesConfig& config) {
    const double a = 1.0 - std::exp(-static_cast<double>(points) / config.score_points_scale);
    const double b = 1.0 - std::exp(-static_cast<double>(frames) / config.score_frames_scale);
    return std::clamp(a * b, 0.01, 1.0);
}

double static_heading(double long_yaw_world,
                      const Eigen::Vector2d& center_world,
                      const FrameContext& frame) {
    const double ego_yaw = frame.T_world_vehicle.yaw_rad();
    const Eigen::Vector3d c_v =
        frame.T_world_vehicle.inverse() * Eigen::Vector3d(center_world.x(), center_world.y(), 0.0);
    const double facing = c_v.y() <= 0.0 ? ego_yaw : ego_yaw + kPi;
    return resolve_pi(long_yaw_world, facing);
}

}  // namespace zopp::boxes::detail
