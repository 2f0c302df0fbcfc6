// SPDX-License-Identifier: MIT
// The bottom of a box far out, where a 32-beam sensor puts no road ring near the object (issue
// 17: box bottoms sat 0.37 m high at 40-80 m on nuScenes, 0.41 m at 120-250 m on Argoverse 2).
// Known answers: the beam floor (beam_floor.hpp) of a return, from an upright and an upside-down
// LiDAR; a car 60 m out on a road climbing at 5 %, a 1 m hedge beside the road, seen by a
// simulated HDL-32E (1.84 m up, beams 1.33 degrees apart), has its bottom within the interval
// its own lowest return and the beam below it leave, and the hedge no longer lifts it.
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "support/ray_box.hpp"
#include "zopp/boxes/beam_floor.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/completion/completion.hpp"

namespace zopp::boxes {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kSensorZ = 1.84;

TEST(BeamFloor, TheNextBeamBelowAtTheReturnsPosition) {
    const core::SE3 up = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    const std::vector<LidarBeams> rig{{up, {-2.0 * kDeg, -1.0 * kDeg, 0.0}, {}}};
    const Eigen::Vector3d p(30.0, 40.0, kSensorZ + 50.0 * std::tan(-1.0 * kDeg));
    const double below = kSensorZ + 50.0 * std::tan(-2.0 * kDeg);
    EXPECT_NEAR(beam_floor_z(p, rig, 0.12 * kDeg), below, 1e-9);
    // The lowest beam has none below it.
    const Eigen::Vector3d low(50.0, 0.0, kSensorZ + 50.0 * std::tan(-2.0 * kDeg));
    EXPECT_EQ(beam_floor_z(low, rig, 0.12 * kDeg), -std::numeric_limits<double>::infinity());
    // Mounted upside down (x forward, z down), the same beams have the opposite elevations in
    // the LiDAR's frame, ascending there: "below" is in the vehicle frame.
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    flip(1, 1) = -1.0;
    flip(2, 2) = -1.0;
    const core::SE3 down(flip, Eigen::Vector3d(0.0, 0.0, kSensorZ));
    const std::vector<LidarBeams> flipped{{down, {0.0, 1.0 * kDeg, 2.0 * kDeg}, {}}};
    EXPECT_NEAR(beam_floor_z(p, flipped, 0.12 * kDeg), below, 1e-9);
}

struct Block {
    Eigen::Vector3d lo, hi;
};

struct Scene {
    std::vector<core::PointXYZI> cloud;
    std::vector<core::PointLabel> labels;
    std::vector<Eigen::Vector3d> car;
};

// One revolution of an HDL-32E (0.2 degree steps) at (0, 0, 1.84) over the road z = grade x,
// the car (labelled) and the hedge blocks; nothing else returns.
Scene scan(double grade, const Block& car, const std::vector<Block>& hedge) {
    Scene s;
    const Eigen::Vector3d o(0.0, 0.0, kSensorZ);
    for (int k = 0; k < 32; ++k) {
        const double e = (-30.67 + 1.3333 * k) * kDeg;
        for (int a = 0; a < 1800; ++a) {
            const double az = a * 0.2 * kDeg;
            const Eigen::Vector3d d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az),
                                    std::sin(e));
            double t = std::numeric_limits<double>::infinity();
            if (grade * d.x() - d.z() > 0.0) t = kSensorZ / (grade * d.x() - d.z());  // the road
            bool is_car = false;
            if (const auto tc = test::hit_box(o, d, car.lo, car.hi); tc && *tc < t) {
                t = *tc;
                is_car = true;
            }
            for (const Block& b : hedge) {
                if (const auto tb = test::hit_box(o, d, b.lo, b.hi); tb && *tb < t) {
                    t = *tb;
                    is_car = false;
                }
            }
            if (!std::isfinite(t) || t > 200.0) continue;
            const Eigen::Vector3d p = o + t * d;
            s.cloud.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()), 0.0F});
            core::PointLabel l;
            if (is_car) {
                l.class_id = static_cast<std::uint16_t>(core::ClassId::kCar);
                l.instance_id = 1;
                s.car.push_back(p);
            }
            s.labels.push_back(l);
        }
    }
    return s;
}

struct FarCar {
    double truth = 0.0;    ///< the road under the car's centre
    double bottom = 0.0;   ///< the box's bottom
    double z_min = 0.0;    ///< the car's lowest return
    double floor_z = 0.0;  ///< where the beam below it passes
};

// The car 60-64.5 m ahead on the road climbing at `grade`, a 1 m hedge along the road's left
// edge (y 4-5 m, in 2 m steps that follow the grade): past the HDL-32E's last road ring in front
// (-2.67 degrees meets a flat road at 39 m) and before the next (-1.33 degrees, 79 m).
FarCar far_car(double grade, const BoxesConfig& config) {
    FarCar out;
    const double x0 = 60.0, x1 = 64.5;
    out.truth = grade * 0.5 * (x0 + x1);
    const Block car{{x0, -0.9, out.truth}, {x1, 0.9, out.truth + 1.5}};
    std::vector<Block> hedge;
    for (double x = 10.0; x < 120.0; x += 2.0)
        hedge.push_back({{x, 4.0, grade * x - 0.2}, {x + 2.0, 5.0, grade * x + 1.0}});
    const Scene s = scan(grade, car, hedge);
    EXPECT_GE(s.car.size(), 3U);
    FrameContext f;
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground::build_ground_model(s.cloud, s.labels, config.ground);
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(
        {T_vehicle_lidar, estimate_beam_elevations(s.cloud, T_vehicle_lidar, {}), {}});
    const Eigen::Vector3d* low = &s.car.at(0);
    for (const Eigen::Vector3d& p : s.car)
        if (p.z() < low->z()) low = &p;
    out.z_min = low->z();
    out.floor_z = beam_floor_z(*low, f.lidars, config.beams.gap_rad);
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kCar;
    t.frames.push_back({0, s.car});
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{t}, std::vector<FrameContext>{f},
                                          config, *completer);
    EXPECT_EQ(r.tracks.size(), 1U);
    if (r.tracks.empty()) return out;
    const core::Box3& b = r.tracks[0].boxes.at(0).box;
    out.bottom = b.center.z() - 0.5 * b.size.z();
    return out;
}

TEST(FarGround, CarPastTheLastRoadRingSitsInItsBeamInterval) {
    BoxesConfig config;
    config.bottom_beam_interval = true;
    const BoxesConfig plane_only;  // the default: the ground model's plane wherever it came from
    for (const double grade : {0.0, 0.05, -0.05}) {
        const FarCar c = far_car(grade, config);
        const double lo = c.floor_z - config.body_clearance_m;
        // The physics the rule rests on: the road under the car lies between the beam below
        // the lowest return, less the body's clearance, and that return (1.4 m + 0.3 m here).
        EXPECT_LT(lo, c.truth) << "grade " << grade;
        EXPECT_GT(c.z_min, c.truth) << "grade " << grade;
        // The bottom: the middle of that interval where the ground was not seen within 8 m,
        // the ground model where it was (climbing, the road rises into the rings ahead); either
        // way within the interval's half-width of the road.
        EXPECT_NEAR(c.bottom, c.truth, 0.5 * (c.z_min - lo)) << "grade " << grade;
    }
    // On the flat road the fill plane under the car mixes the road ring at 39 m with the
    // hedge's returns 1 m up (the failure seen on nuScenes at 40-80 m): 0.38 m high. The bottom
    // is the interval's middle, which the hedge does not enter.
    const FarCar flat = far_car(0.0, config);
    const FarCar plane = far_car(0.0, plane_only);
    EXPECT_GT(plane.bottom - plane.truth, 0.3);
    EXPECT_NEAR(flat.bottom, 0.5 * (flat.floor_z - config.body_clearance_m + flat.z_min), 1e-6);
}

}  // namespace
}  // namespace zopp::boxes
