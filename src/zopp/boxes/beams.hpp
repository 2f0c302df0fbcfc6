// SPDX-License-Identifier: MIT
// The beam elevations of a spinning LiDAR, estimated from its own returns, and the ceiling they
// put on an object's top. A spinning LiDAR fires a fixed set of lasers at fixed elevations
// (nuScenes' HDL-32E: 32 beams 1.33 degrees apart; Argoverse 2's VLP-32C: 32 beams, 0.33 to 4
// degrees apart), so in the sensor's own frame a frame's returns fall on a few thin cones. An
// object's highest return lies on one of them; the next beam above passed over the object
// without a return, so the object's top lies between the two (the roof of a car 30 m away falls
// between beams 0.7 m apart). Pure.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"

namespace zopp::boxes {

struct BeamConfig {
    /// Returns nearer than this (horizontal, m) are left out: a laser sits a few centimetres off
    /// the sensor's axis, which shifts the elevation of a near return by tenths of a degree.
    double min_range_m = 8.0;
    /// Sorted elevations further apart than this start a new beam. Within a beam the returns of
    /// one frame spread by hundredths of a degree; the densest published pattern of the
    /// common sensors (VLP-32C, Pandar64, OS1) has beams 0.33 degrees apart or more.
    double gap_rad = 0.12 * 3.14159265358979323846 / 180.0;
    /// A beam needs this share of the returns that one beam would get on average (a scatter of
    /// stray returns between beams, rain or multipath, makes no beam).
    double min_share = 0.1;
};

/// One LiDAR of the rig: where it is and the elevations (rad, ascending) of its beams.
struct LidarBeams {
    core::SE3 T_vehicle_lidar;
    std::vector<double> elevations_rad;
};

/// Elevations of the beams of one LiDAR from its returns (in the vehicle frame) of a frame;
/// empty when there are too few returns to tell.
[[nodiscard]] std::vector<double> estimate_beam_elevations(
    std::span<const core::PointXYZI> points_vehicle,
    const core::SE3& T_vehicle_lidar,
    const BeamConfig& config);

/// The vehicle-frame height at which the next beam above the return p (vehicle frame) passes
/// over p's horizontal position, the lowest over the LiDARs (each one's next beam above p saw
/// nothing of the object, or it would have a higher return; a LiDAR that covers only part of
/// the azimuth would need its field of view here, which the sequence format does not carry);
/// +infinity when no LiDAR has a beam above p (the object may go on above the field of view).
[[nodiscard]] double beam_ceiling_z(const Eigen::Vector3d& p_vehicle,
                                    std::span<const LidarBeams> lidars,
                                    double gap_rad);

}  // namespace zopp::boxes
