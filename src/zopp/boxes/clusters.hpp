// SPDX-License-Identifier: MIT
// The per-frame largest-cluster filter of a track's points: mislabelled returns elsewhere in the
// scene (mask bleeding, wrong associations) are scattered and small, the object itself is one
// dense blob. Across the line of sight an object's returns lie an azimuth step apart (0.35 m at
// 100 m for 0.2 degrees), but along it they lie where successive beams land: two beams dtheta
// apart meet a body whose profile rises alpha to the ray range x dtheta / tan(alpha) apart (a
// car's profile from bumper to roof, about 20 degrees: 3.2 m at 50 m for nuScenes' 1.33-degree
// beams), and a ring that meets a rear face may pass over the boot or a pickup's bed and meet
// the body again metres farther. So the cell grows along the ray only, up to half the class's
// length (docs/boxes.md, "Session 8"). Pure.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/beams.hpp"
#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/interpret.hpp"

namespace zopp::boxes::detail {

/// The points of the largest 8-connected group of occupied BEV cells of size gap_m (ties: the
/// group of the lowest cell). Deterministic; all points when there are fewer than 5.
void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s);

/// The same with cells of along_gap_m along the line of sight from sensor_xy (through the
/// points' mean) by gap_m across it; along_gap_m <= gap_m: the square cells above.
void largest_cluster(const std::vector<Eigen::Vector3d>& points,
                     double gap_m,
                     const Eigen::Vector2d& sensor_xy,
                     double along_gap_m,
                     std::vector<Eigen::Vector3d>& out,
                     Scratch& s);

/// The rig's beam step (rad) in the direction of point_vehicle: per LiDAR with elevations, the
/// gap between the two beams around the point's elevation in that LiDAR's frame (outside the
/// fan: its nearest gap); the smallest over the LiDARs (the finest pattern that sees it); 0
/// when no LiDAR has two beams.
[[nodiscard]] double beam_step_rad(const Eigen::Vector3d& point_vehicle,
                                   std::span<const LidarBeams> lidars);

/// The cell along the line of sight of an object at range_m: where beams beam_step_rad apart
/// land on a body rising face_angle_rad to the ray, range x step / tan(angle), at most hidden_m
/// (the most of a body a ring passes over between two faces; <= 0: no cap) and never less than
/// gap_m (face_angle_rad or beam_step_rad <= 0: gap_m).
[[nodiscard]] double along_ray_gap_m(double range_m,
                                     double beam_step_rad,
                                     double gap_m,
                                     double face_angle_rad,
                                     double hidden_m = 0.0);

// Per frame, only the largest cluster is kept (BEV cells of cluster_gap_m joined by
// 8-connectivity, grown along the line of sight to along_ray_gap_m with cluster_face_angle_rad
// and cluster_hidden_fraction x the class's table length). Empty frames go.
TrackPoints clustered(const TrackPoints& track,
                      std::span<const FrameContext> frames,
                      const BoxesConfig& config,
                      BoxesCounts& counts);

}  // namespace zopp::boxes::detail
