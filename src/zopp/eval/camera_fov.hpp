// SPDX-License-Identifier: MIT
// The paper's dagger setting for boxes (section 4, "we calculate the performance of each
// perception task by excluding regions outside the field of view of multiple cameras"): a box
// belongs to the region the cameras see when its centre projects into some camera's image in
// front of it. Ground truth and predictions outside are both left out, so the region is excluded,
// not counted as misses or false positives.
#pragma once

#include <span>
#include <vector>

#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"

namespace zopp::eval {

/// True when the centre of box_vehicle (a box in the vehicle frame) projects inside some
/// camera's image at positive depth (through the full camera model, distortion included).
[[nodiscard]] bool in_camera_fov(const core::Box3& box_vehicle,
                                 std::span<const core::CameraSensor> cameras);

/// The tracks with only their boxes in the cameras' field of view; tracks left without a box are
/// dropped.
[[nodiscard]] std::vector<core::Track> tracks_in_camera_fov(
    const std::vector<core::Track>& tracks, std::span<const core::CameraSensor> cameras);

}  // namespace zopp::eval
