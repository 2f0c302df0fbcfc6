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
#include "support/simulated_return.hpp"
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
            test::add_return(s.cloud, s.labels, p,
                             is_car ? std::optional(core::ClassId::kCar) : std::nullopt);
            if (is_car) s.car.push_back(p);
        }
    }
    return s;
}

struct FarCar {
    double truth = 0.0;     ///< the road under the car's centre
    double bottom = 0.0;    ///< the box's bottom
    double z_min = 0.0;     ///< the car's lowest return
    double floor_z = 0.0;   ///< where the beam below it passes
    double plane = 0.0;     ///< the ground model's height under the car's centre
    double plane_sd = 0.0;  ///< its spread
    double radius = 0.0;    ///< how far its evidence lies
};

// A 1 m hedge along the road's left edge (y 4-5 m, in 2 m steps that follow the grade).
std::vector<Block> hedge(double grade) {
    std::vector<Block> h;
    for (double x = 10.0; x < 120.0; x += 2.0)
        h.push_back({{x, 4.0, grade * x - 0.2}, {x + 2.0, 5.0, grade * x + 1.0}});
    return h;
}

// The car 60-64.5 m ahead on the road climbing at `grade`, among `scenery`: past the HDL-32E's
// last road ring in front (-2.67 degrees meets a flat road at 39 m) and before the next (-1.33
// degrees, 79 m).
FarCar far_car(double grade,
               const std::vector<Block>& scenery,
               const BoxesConfig& config,
               const ground::GroundModel* ground_given = nullptr) {
    FarCar out;
    const double x0 = 60.0, x1 = 64.5;
    out.truth = grade * 0.5 * (x0 + x1);
    const Block car{{x0, -0.9, out.truth}, {x1, 0.9, out.truth + 1.5}};
    const Scene s = scan(grade, car, scenery);
    EXPECT_GE(s.car.size(), 3U);
    FrameContext f;
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground_given != nullptr
                   ? *ground_given
                   : ground::build_ground_model(s.cloud, s.labels, config.ground);
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(
        {T_vehicle_lidar, estimate_beam_elevations(s.cloud, T_vehicle_lidar, {}), {}});
    const Eigen::Vector3d* low = &s.car.at(0);
    for (const Eigen::Vector3d& p : s.car)
        if (p.z() < low->z()) low = &p;
    out.z_min = low->z();
    out.floor_z = beam_floor_z(*low, f.lidars, config.beams.gap_rad);
    out.plane = f.ground.ground_height_m(0.5 * (x0 + x1), 0.0);
    out.plane_sd = f.ground.height_sd_m(0.5 * (x0 + x1), 0.0);
    out.radius = f.ground.evidence_radius_m(0.5 * (x0 + x1), 0.0);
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
    config.ground.grade_sd = 0.02;  // the plane's spread grows 2 cm a metre past its cells
    BoxesConfig plane_only;         // the ground model's plane wherever it came from
    plane_only.bottom_beam_interval = false;
    for (const double grade : {0.0, 0.05, -0.05}) {
        const FarCar c = far_car(grade, hedge(grade), config);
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
    // On the flat road the fill plane under the car is the hedge's face, hit 0.38 m up by the
    // beam that hits the car (the failure seen on nuScenes at 40-80 m): its cells agree, only
    // the carry says it may be wrong. With a 2 % grade prior the bottom, that plane's prior
    // truncated to the interval (session 8), comes down off it; by default (no grade prior:
    // the cells fit one plane) it stays near it.
    const FarCar flat = far_car(0.0, hedge(0.0), config);
    const FarCar plane = far_car(0.0, hedge(0.0), plane_only);
    EXPECT_GT(plane.bottom - plane.truth, 0.3);
    EXPECT_NEAR(flat.bottom,
                truncated_normal_mean(flat.plane, flat.plane_sd,
                                      flat.floor_z - config.body_clearance_m, flat.z_min),
                1e-3);  // read at the fitted box's centre, a few centimetres off the car's
    EXPECT_LT(flat.bottom, plane.bottom - 0.15) << "sd " << flat.plane_sd;
    EXPECT_NEAR(far_car(0.0, hedge(0.0), BoxesConfig{}).bottom, plane.bottom, 0.02);
}

// Session 8: the bottom between the plane and the beams (beam_floor.hpp truncated_normal_mean).
TEST(BeamFloor, TruncatedNormalMeanKnownAnswers) {
    const double half_normal = std::sqrt(2.0 / kPi);  // E|Z|, Z ~ N(0, 1)
    EXPECT_NEAR(truncated_normal_mean(0.0, 1.0, 0.0, 40.0), half_normal, 1e-9);
    EXPECT_NEAR(truncated_normal_mean(0.0, 1.0, -40.0, 0.0), -half_normal, 1e-9);
    EXPECT_NEAR(truncated_normal_mean(3.0, 2.0, 1.0, 5.0), 3.0, 1e-12);  // symmetric about it
    // Inside and narrow: the prior; unknown spread: the middle; far outside: the nearer end,
    // less sd^2 / distance (the tail's mean excess), never past it.
    EXPECT_NEAR(truncated_normal_mean(0.2, 0.01, -1.0, 0.5), 0.2, 1e-9);
    EXPECT_NEAR(truncated_normal_mean(0.2, std::numeric_limits<double>::infinity(), -1.0, 0.5),
                -0.25, 1e-12);
    EXPECT_NEAR(truncated_normal_mean(2.5, 0.1, -1.0, 0.5), 0.5 - 0.01 / 2.0, 2e-4);
    EXPECT_NEAR(truncated_normal_mean(-50.0, 0.1, -1.0, 0.5), -1.0, 1e-3);
    EXPECT_GE(truncated_normal_mean(-50.0, 0.1, -1.0, 0.5), -1.0);
}

// A level ground model at `height_m` over x -10..150 m, y -40..40 m, every cell's plane carried
// `radius_m` with spread `sd_m` (ground::PlaneSpread).
ground::GroundModel level_model(double height_m, std::uint8_t radius_m, double sd_m) {
    ground::GroundModel g;
    g.x0_m = -10.0;
    g.y0_m = -40.0;
    g.nx = 160;
    g.ny = 80;
    g.height_m.assign(g.nx * g.ny, static_cast<float>(height_m));
    g.kept.assign(g.nx * g.ny, 0U);
    g.fill_radius_cells.assign(g.nx * g.ny, radius_m);
    g.fill_sd_cm.assign(g.nx * g.ny, static_cast<std::uint8_t>(std::lround(100.0 * sd_m)));
    return g;
}

// The car 60 m out on a flat road; no ground seen within 16 m of it, and the plane under it
// stands 1 m up: its window mixed a road ring with a raised verge's cells a metre above it, so
// one plane fits them badly (residual 0.5 m). The beams bound the bottom to [-1.26, 0.44] m
// (the lowest return is the -1.33 degree beam's at the front face; the beam below passes
// 0.96 m under the road there). Without the rule the bottom is the lowest return, 0.44 m up
// (the snap takes min(z_min, plane)); the interval's middle is 0.41 m under the road; the
// truncated prior's mean 0.19 m up. Where the verge's cells fit one plane (spread 5 cm) the log
// shows nothing wrong with it: the bottom stays at the lowest return.
TEST(FarGround, FarCarUnderAVergesPlaneSitsNearTheRoad) {
    const BoxesConfig config;
    const ground::GroundModel verge = level_model(1.0, 32, 0.5);
    const FarCar c = far_car(0.0, {}, config, &verge);
    EXPECT_NEAR(c.floor_z - config.body_clearance_m, -1.26, 0.02);
    EXPECT_NEAR(c.z_min, 0.44, 0.02);
    EXPECT_NEAR(c.bottom, c.truth, 0.25)
        << "interval " << c.floor_z - config.body_clearance_m << " .. " << c.z_min;
    EXPECT_LT(c.bottom, c.z_min - 0.2);  // below the lowest return
    BoxesConfig plane_only;
    plane_only.bottom_beam_interval = false;
    EXPECT_GT(far_car(0.0, {}, plane_only, &verge).bottom - c.truth, 0.4);
    const ground::GroundModel tight = level_model(1.0, 32, 0.05);
    EXPECT_NEAR(far_car(0.0, {}, config, &tight).bottom, c.z_min, 0.02);
}

// The same car with the ground model built from the scan: the road alone, seen by the rings at
// 39 and 79 m, so the plane is right (within 2 cm) and its cells agree (spread 5 cm), though
// carried 16 m. The bottom stays on the plane, where the interval's middle alone (session 7's
// rule) is 0.41 m under the road.
TEST(FarGround, FarCarOnAPlanarRoadKeepsThePlane) {
    const BoxesConfig config;
    const FarCar c = far_car(0.0, {}, config);
    EXPECT_GT(c.radius, config.ground.seen_radius_m);
    EXPECT_NEAR(c.plane, c.truth, 0.02);
    const double middle = 0.5 * (c.floor_z - config.body_clearance_m + c.z_min);
    EXPECT_GT(std::abs(middle - c.truth), 0.3);
    EXPECT_NEAR(c.bottom, c.plane, 0.02)
        << "sd " << c.plane_sd << " interval " << c.floor_z - config.body_clearance_m << " .. "
        << c.z_min;
}

}  // namespace
}  // namespace zopp::boxes
