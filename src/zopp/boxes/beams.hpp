// SPDX-License-Identifier: MIT
// The beam elevations of a spinning LiDAR, estimated from its own returns, and the ceiling they
// put on an object's top. A spinning LiDAR fires a fixed set of lasers at fixed elevations
// (nuScenes' HDL-32E: 32 beams 1.33 degrees apart; Argoverse 2's VLP-32C: 32 beams, 0.33 to 4
// degrees apart), so in the sensor's own frame a frame's returns fall on a few thin cones. An
// object's highest return lies on one of them; a beam above it that passed over the object went
// on without a return from it, so the object's top lies between the two (the roof of a car 30 m
// away falls between beams 0.7 m apart). Whether the beam above passed over is read from what
// it returned in the object's direction (docs/boxes.md, "Height"). A beam that only ever sees the
// sky returns nothing, so the frame cannot show it: the sensor's beam table (sequence.json's
// beam_elevations_deg) can (beams_with_table; docs/boxes.md, "Session 8"). Pure.
#pragma once

#include <cstddef>
#include <limits>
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
    /// Read what each beam above an object's highest return sent back in its direction
    /// (beam_ceiling): off, the next beam above is the ceiling. Measured, left off by default:
    /// docs/boxes.md, "Height" (real logs gain, the synthetic seeds lose).
    bool read_above = false;
};

/// Azimuth bins of LidarBeams::farthest_m: 0.5 degrees, coarser than any common spinning
/// LiDAR's azimuth step (0.1-0.35 degrees), so a beam's bin is empty only where that beam
/// returned nothing.
inline constexpr std::size_t kAzimuthBins = 720;

/// One LiDAR of the rig: where it is, the elevations (rad, ascending, in its own frame) of its
/// beams, and what each beam returned in each direction.
struct LidarBeams {
    core::SE3 T_vehicle_lidar;
    std::vector<double> elevations_rad;
    /// Per beam and azimuth bin (beam-major, kAzimuthBins a beam) the farthest horizontal range
    /// (m, in the LiDAR's frame) of that beam's returns in the frame, 0 where it returned
    /// nothing. Empty: not recorded; every next beam above then counts as passing over.
    std::vector<float> farthest_m;
};

/// Elevations of the beams of one LiDAR from its returns (in the vehicle frame) of a frame;
/// empty when there are too few returns to tell.
[[nodiscard]] std::vector<double> estimate_beam_elevations(
    std::span<const core::PointXYZI> points_vehicle,
    const core::SE3& T_vehicle_lidar,
    const BeamConfig& config);

/// One LiDAR's beams from its returns (vehicle frame) of a frame: the elevations
/// (estimate_beam_elevations) and each beam's farthest return per azimuth bin (a return is on
/// the beam whose elevation is within gap_rad of its own; returns between beams and nearer than
/// min_range_m are left out), the latter only with config.read_above.
[[nodiscard]] LidarBeams lidar_beams(std::span<const core::PointXYZI> points_vehicle,
                                     const core::SE3& T_vehicle_lidar,
                                     const BeamConfig& config);

/// The beams of a LiDAR from the frame's estimate and the sensor's beam table (radians,
/// ascending, in the LiDAR's frame; sequence.json's beam_elevations_deg): the table's beams,
/// each replaced by the estimated beam within half the table's spacing around it where there is
/// one (a unit's lasers sit a little off its datasheet), the others as the table says (a beam
/// that saw only the sky, or too little to count, is still there). The estimate alone where the
/// table is empty or does not fit (fewer than half of the estimated beams within a quarter of
/// the table's spacing of one of its beams: another sensor's table, or angles in another frame).
[[nodiscard]] std::vector<double> beams_with_table(const std::vector<double>& estimated_rad,
                                                   std::span<const double> table_rad);

/// lidar_beams with the sensor's beam table (beams_with_table); empty table: lidar_beams.
[[nodiscard]] LidarBeams lidar_beams(std::span<const core::PointXYZI> points_vehicle,
                                     const core::SE3& T_vehicle_lidar,
                                     const BeamConfig& config,
                                     std::span<const double> table_rad);

/// What the beams above an object's highest return say of its top (vehicle-frame heights).
struct BeamCeiling {
    /// The lowest beam above that went on past the object: the top is below it.
    double passed_z = std::numeric_limits<double>::infinity();
    /// The lowest beam above (below passed_z) that returned nothing in the object's direction:
    /// it passed over and found nothing within range behind (sky, a far ground), or the object
    /// stopped it and sent nothing back (dark paint, glass, hair). Which is likelier depends on
    /// how often that beam is silent just beside the object (beside_silent) against how often
    /// the object sends nothing back from a beam that hits it (silent_share).
    double silent_z = std::numeric_limits<double>::infinity();
    /// That beam's share of silent bins among its bins within 3 degrees beside the object's
    /// silhouette that returned nothing or from beyond the object, as (silent + 1) / (n + 2).
    double beside_silent = 1.0;
};

/// What the beams above the return p (vehicle frame) passed over, the lowest over the LiDARs;
/// +infinity where no LiDAR has such a beam (the object may go on above the field of view).
/// "Above" is in the vehicle frame: on a LiDAR mounted upside down (Argoverse 2's lower one)
/// the beams above p are those of lower elevation in its own frame. A beam above p, in p's
/// azimuth bin:
/// - returned from farther than p: it went on past the object (passed_z);
/// - returned from p's range or nearer: it hit the object (a return the object's points left
///   out) or something in front of it: it bounds nothing, the next one up is tried;
/// - returned nothing: it is silent_z (the lowest such beam), with how often it is silent
///   beside the object's silhouette (`object_vehicle`: the object's returns), and the next
///   one up is tried.
/// Without config.read_above or farthest_m the next beam above is passed_z. (A LiDAR that covers
/// only part of the azimuth would need its field of view here, which the sequence format does not
/// carry.)
[[nodiscard]] BeamCeiling beam_ceiling(const Eigen::Vector3d& p_vehicle,
                                       std::span<const Eigen::Vector3d> object_vehicle,
                                       std::span<const LidarBeams> lidars,
                                       const BeamConfig& config);

/// How often the object sends nothing back from a beam that hits it: over its silhouette (per
/// LiDAR, the azimuth bins and beams its returns span) the share of the cells without any
/// return among those with one of its returns or none, as (silent + 1) / (cells + 2) (a few
/// cells say little: one return gives 1/3). 1/2 where no LiDAR has beams recorded.
[[nodiscard]] double silent_share(std::span<const Eigen::Vector3d> object_vehicle,
                                  std::span<const LidarBeams> lidars,
                                  double gap_rad);

}  // namespace zopp::boxes
