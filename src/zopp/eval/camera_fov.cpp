// SPDX-License-Identifier: MIT
#include "zopp/eval/camera_fov.hpp"

namespace zopp::eval {

bool in_camera_fov(const core::Box3& box_vehicle, std::span<const core::CameraSensor> cameras) {
    for (const core::CameraSensor& camera : cameras) {
        const Eigen::Vector3d p_camera = camera.T_vehicle_camera.inverse() * box_vehicle.center;
        if (p_camera.z() <= 0.0) continue;
        const auto pixel = camera.model.project(p_camera);
        if (pixel && camera.model.in_image(*pixel)) return true;
    }
    return false;
}

std::vector<core::Track> tracks_in_camera_fov(const std::vector<core::Track>& tracks,
                                              std::span<const core::CameraSensor> cameras) {
    std::vector<core::Track> out;
    for (const core::Track& track : tracks) {
        core::Track kept = track;
        kept.boxes.clear();
        for (const core::TrackBox& box : track.boxes) {
            if (in_camera_fov(box.box, cameras)) kept.boxes.push_back(box);
        }
        if (!kept.boxes.empty()) out.push_back(std::move(kept));
    }
    return out;
}

}  // namespace zopp::eval
