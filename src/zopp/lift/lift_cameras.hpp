// SPDX-License-Identifier: MIT
// The per-camera steps of lift_points: projection, the mask under each point, Algorithm 1 per
// camera, and the combination of the cameras' labels per point.
#pragma once

#include <cstddef>
#include <span>

#include "zopp/lift/lift_workspace.hpp"

namespace zopp::lift {

// Per camera (in parallel): projection, the mask under each point, Algorithm 1.
void label_cameras(std::span<const core::PointXYZI> points,
                   std::span<const LiftCamera> cameras,
                   const LiftConfig& config,
                   LiftWorkspace::Buffers& ws);

// Combine the cameras, in camera order: a thing label beats a stuff label; between thing labels
// the higher track score wins, then the earlier camera; the stuff label is the first camera's
// that sees the point outside every thing mask. A camera whose filter removed the point from a
// mask gives it no label at all (its semantic mask shows the thing there too).
void combine_cameras(std::size_t n,
                     std::span<const LiftCamera> cameras,
                     LiftCounts& counts,
                     LiftWorkspace::Buffers& ws);

}  // namespace zopp::lift
