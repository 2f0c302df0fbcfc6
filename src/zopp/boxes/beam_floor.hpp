// SPDX-License-Identifier: MIT
// The floor the beam below an object's lowest return puts under the object (the bottom's
// counterpart of beam_ceiling_z, beams.hpp). That beam reached the object's horizontal position
// lower than the lowest return and gave no return from the object: either it passed under the
// body (a car's sill or bumper stands 0.13-0.3 m above the road) or it met the ground before the
// object. Unless a crest or another object hid the object's lower part, the object's bottom
// therefore lies between that beam's height there, less the body's clearance, and its lowest
// return. The bottom within that interval: the ground model's plane as a prior whose spread
// grows with the distance it was carried, truncated to the interval. Pure.
#pragma once

#include <span>

#include <Eigen/Core>

#include "zopp/boxes/beams.hpp"

namespace zopp::boxes {

/// The vehicle-frame height at which the nearest beam below the return p (vehicle frame) passes
/// over p's horizontal position, the highest over the LiDARs; -infinity when no LiDAR has a beam
/// below p. "Below" is in the vehicle frame: a LiDAR mounted upside down (Argoverse 2's lower
/// one) has its ascending elevations descending there. Beams within gap_rad of p's own
/// elevation are p's beam.
[[nodiscard]] double beam_floor_z(const Eigen::Vector3d& p_vehicle,
                                  std::span<const LidarBeams> lidars,
                                  double gap_rad);

/// The mean of a normal prior N(prior_m, sd_m^2) truncated to [lo_m, hi_m] (lo_m <= hi_m): the
/// expected bottom when the beams bound it to the interval with equal likelihood inside and the
/// ground plane says prior_m. Inside the interval and with sd_m small against it, prior_m; far
/// outside, the nearest end; sd_m large (or infinite), the middle.
[[nodiscard]] double truncated_normal_mean(double prior_m, double sd_m, double lo_m, double hi_m);

}  // namespace zopp::boxes
