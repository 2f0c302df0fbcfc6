// SPDX-License-Identifier: MIT
// The per-frame largest-cluster filter (zopp/boxes/clusters.hpp): known answers. Its cells grow
// along the line of sight to where successive beams land on a car's profile (range x beam step /
// tan 20 degrees), up to half the class's length, never across it: a far car's rings on its
// bumper and its rear window stay together, while a neighbour beside it, and one parked behind
// it, stay out.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "zopp/boxes/clusters.hpp"

namespace zopp::boxes::detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kSensorZ = 1.84;

// nuScenes' HDL-32E: 32 beams 1.33 degrees apart from -30.67 to +10.67, 1.84 m up.
LidarBeams hdl32() {
    LidarBeams l;
    l.T_vehicle_lidar = core::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, kSensorZ));
    for (int k = 0; k < 32; ++k)
        l.elevations_rad.push_back((-30.67 + 1.3333 * k) * kDeg);
    return l;
}

// A point `along_m` from the sensor on the ray at azimuth az_rad, `across_m` to its left.
Eigen::Vector3d at(double az_rad, double along_m, double across_m, double z_m) {
    const Eigen::Vector2d u(std::cos(az_rad), std::sin(az_rad)), v(-u.y(), u.x());
    const Eigen::Vector2d p = along_m * u + across_m * v;
    return {p.x(), p.y(), z_m};
}

constexpr double kCarHalfLength_m = 0.5 * 4.75;  // the table's car (completion.cpp), halved

// A car end-on at 80 m, 10 degrees off the x axis: a row of 6 returns on its rear bumper and,
// 2.2 m farther along the ray, a row of 4 on its rear window (the ring above passed over the
// boot). Both rows are the car.
std::vector<Eigen::Vector3d> far_car(double az_rad) {
    std::vector<Eigen::Vector3d> pts;
    for (int k = 0; k < 6; ++k)
        pts.push_back(at(az_rad, 80.0, -0.8 + 0.32 * k, 0.6));
    for (int k = 0; k < 4; ++k)
        pts.push_back(at(az_rad, 82.2, -0.45 + 0.3 * k, 1.2));
    return pts;
}

TEST(Clusters, AlongRayGapIsRangeTimesBeamStepOverTanFaceAngle) {
    // 100 m x 1.3333 degrees / tan 20 degrees = 6.39 m, capped at half a car; near, the square
    // cell.
    EXPECT_NEAR(along_ray_gap_m(100.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg), 6.394, 1e-3);
    EXPECT_DOUBLE_EQ(along_ray_gap_m(100.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg, kCarHalfLength_m),
                     kCarHalfLength_m);
    EXPECT_DOUBLE_EQ(along_ray_gap_m(10.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg, kCarHalfLength_m), 1.0);
    EXPECT_DOUBLE_EQ(along_ray_gap_m(100.0, 1.3333 * kDeg, 1.0, 0.0), 1.0);  // off
    EXPECT_DOUBLE_EQ(along_ray_gap_m(100.0, 0.0, 1.0, 20.0 * kDeg), 1.0);    // no beams known
}

TEST(Clusters, BeamStepIsTheGapAroundThePointsElevation) {
    const std::vector<LidarBeams> rig{hdl32()};
    // 80 m out at 0.6 m: 0.9 degrees below the sensor, between two beams 1.3333 degrees apart.
    EXPECT_NEAR(beam_step_rad(at(0.3, 80.0, 0.0, 0.6), rig), 1.3333 * kDeg, 1e-9);
    // Above the fan (+10.67): its nearest gap.
    EXPECT_NEAR(beam_step_rad(Eigen::Vector3d(10.0, 0.0, 10.0), rig), 1.3333 * kDeg, 1e-9);
    // A second, finer LiDAR (0.33 degrees) decides: the finest pattern that sees it.
    LidarBeams fine = hdl32();
    for (double& e : fine.elevations_rad)
        e = -5.0 * kDeg + (e + 30.67 * kDeg) * 0.33 / 1.3333;
    const std::vector<LidarBeams> two{hdl32(), fine};
    EXPECT_NEAR(beam_step_rad(at(0.3, 80.0, 0.0, 0.6), two), 0.33 * kDeg, 1e-6);
    EXPECT_DOUBLE_EQ(beam_step_rad(at(0.3, 80.0, 0.0, 0.6), {}), 0.0);
}

TEST(Clusters, FarCarKeepsBothRingsAlongTheRay) {
    const double az = 10.0 * kDeg;
    const std::vector<Eigen::Vector3d> pts = far_car(az);
    Scratch s;
    std::vector<Eigen::Vector3d> out;
    // Square 1 m cells split the rows (2.2 m apart) and keep the bumper's 6 alone: the box
    // would stand on the bumper, 2.2 m short of its rear window.
    largest_cluster(pts, 1.0, out, s);
    EXPECT_EQ(out.size(), 6U);
    const double along =
        along_ray_gap_m(81.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg, kCarHalfLength_m);  // 2.375 m
    largest_cluster(pts, 1.0, Eigen::Vector2d::Zero(), along, out, s);
    EXPECT_EQ(out.size(), pts.size());
}

TEST(Clusters, NeighbourBesideStaysOutAcrossTheRay) {
    const double az = 10.0 * kDeg;
    std::vector<Eigen::Vector3d> pts = far_car(az);
    // 4 bled returns of a car parked beside it, 2.1 m across the ray: as far as before.
    for (int k = 0; k < 4; ++k)
        pts.push_back(at(az, 80.2 + 0.3 * k, 2.1 + 0.8 + 0.1 * k, 0.7));
    Scratch s;
    std::vector<Eigen::Vector3d> out;
    const double along = along_ray_gap_m(81.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg, kCarHalfLength_m);
    largest_cluster(pts, 1.0, Eigen::Vector2d::Zero(), along, out, s);
    EXPECT_EQ(out.size(), 10U);
    for (const Eigen::Vector3d& p : out)
        EXPECT_LT(p.head<2>().dot(Eigen::Vector2d(-std::sin(az), std::cos(az))), 1.0);
}

TEST(Clusters, HalfTheLengthKeepsTheCarBehindOut) {
    // 4 bled returns of a car parked 1 m behind it (its far end at 84.75 m): 3.55 m beyond the
    // rear window's row. The uncapped cell at 81 m (5.18 m) takes them in; half a car does not.
    const double az = 10.0 * kDeg;
    std::vector<Eigen::Vector3d> pts = far_car(az);
    for (int k = 0; k < 4; ++k)
        pts.push_back(at(az, 85.75 + 0.2 * k, -0.6 + 0.4 * k, 0.8));
    Scratch s;
    std::vector<Eigen::Vector3d> out;
    largest_cluster(pts, 1.0, Eigen::Vector2d::Zero(),
                    along_ray_gap_m(81.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg), out, s);
    EXPECT_EQ(out.size(), 14U);
    largest_cluster(pts, 1.0, Eigen::Vector2d::Zero(),
                    along_ray_gap_m(81.0, 1.3333 * kDeg, 1.0, 20.0 * kDeg, kCarHalfLength_m), out,
                    s);
    EXPECT_EQ(out.size(), 10U);
}

TEST(Clusters, ClusteredReadsTheFramesBeams) {
    // Through clustered(): the frame's LiDAR gives the step, the sensor the ray.
    TrackPoints t;
    t.id = 7;
    t.class_id = core::ClassId::kCar;
    t.frames.push_back({0, far_car(10.0 * kDeg)});
    std::vector<FrameContext> frames(1);
    frames[0].sensor_vehicle = Eigen::Vector3d(0.0, 0.0, kSensorZ);
    frames[0].lidars = {hdl32()};
    BoxesConfig config;
    BoxesCounts counts;
    EXPECT_EQ(clustered(t, frames, config, counts).frames.at(0).points.size(), 10U);
    EXPECT_EQ(counts.outlier_points, 0U);
    config.cluster_face_angle_rad = 0.0;  // square cells: the rear window's row goes
    BoxesCounts square;
    EXPECT_EQ(clustered(t, frames, config, square).frames.at(0).points.size(), 6U);
    EXPECT_EQ(square.outlier_points, 4U);
    frames[0].lidars.clear();  // no beams known: square cells
    BoxesCounts none;
    EXPECT_EQ(clustered(t, frames, BoxesConfig{}, none).frames.at(0).points.size(), 6U);
}

}  // namespace
}  // namespace zopp::boxes::detail
