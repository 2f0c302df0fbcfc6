// SPDX-License-Identifier: MIT
// Boxes from a simulated 32-beam spinning LiDAR (beams 1.33 degrees apart from -30.67 to +10.67,
// as nuScenes' HDL-32E, 1.84 m up): ray-cast returns from a car, the road and a ring of
// buildings, so that the beams are estimated from the cloud as on a real sensor. Known answers:
// the beam elevations; a car seen end-on from 30 m gets its length along the line of sight and
// a height within 0.15 m although its roof falls between two beams; the same car end-on, in the
// next lane, turned 15 degrees and broadside (cross traffic), at 10 and 20 Hz azimuth steps, from
// one frame and from a short static track, gets its heading within 5 degrees (mod 180) and its
// height within 0.15 m; far single-face views (10-30 returns on one ring: end-on at 60 and 75 m,
// broadside at 70 m with part of its side hidden by a nearer wall, a 0.6 m corner patch of the
// rear face of a car parked across the road at 33 m) get their heading and are pushed away from
// the sensor behind the visible face.
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "support/ray_box.hpp"
#include "support/simulated_return.hpp"
#include "zopp/boxes/beams.hpp"
#include "zopp/boxes/height.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/completion/completion.hpp"

namespace zopp::boxes {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSensorZ = 1.84;

std::vector<double> hdl32_elevations() {
    std::vector<double> e;
    for (int k = 0; k < 32; ++k)
        e.push_back((-30.67 + 1.3333 * k) * kPi / 180.0);
    return e;
}

struct Scan {
    std::vector<core::PointXYZI> cloud;
    std::vector<core::PointLabel> labels;
    std::vector<Eigen::Vector3d> car;
};

struct Block {
    Eigen::Vector3d lo, hi;
};

// An upright car box: centre of its footprint (z = 0 is the road), size, heading.
struct Car {
    Eigen::Vector2d center;
    Eigen::Vector3d size;
    double yaw_rad = 0.0;
};

Car car_from_corners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return {0.5 * (lo + hi).head<2>(), hi - lo, 0.0};
}

// Ray against the car: in the car's own frame it is an axis-aligned box.
std::optional<double> hit_car(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Car& c) {
    const double cs = std::cos(c.yaw_rad), sn = std::sin(c.yaw_rad);
    const Eigen::Vector3d q(o.x() - c.center.x(), o.y() - c.center.y(), o.z());
    const Eigen::Vector3d oc(cs * q.x() + sn * q.y(), -sn * q.x() + cs * q.y(), q.z());
    const Eigen::Vector3d dc(cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y(), d.z());
    const Eigen::Vector3d half(0.5 * c.size.x(), 0.5 * c.size.y(), 0.0);
    return test::hit_box(oc, dc, -half, half + Eigen::Vector3d(0.0, 0.0, c.size.z()));
}

// What surrounds the car and how its surfaces return: by default buildings wall_m = 60 m away,
// 30 m tall, every ray returns within 120 m, and the whole car returns.
struct Surroundings {
    bool buildings = true;
    double max_range_m = 120.0;                                           ///< beyond: no return
    double car_silent_above_m = std::numeric_limits<double>::infinity();  ///< glass, no return
    double wall_m = 60.0;  ///< the buildings' distance
};

// One revolution (azimuth step az_step_deg) of the sensor at (0, 0, 1.84) over a flat road, a
// car, unlabelled blocks (walls) and the surroundings. Only the faces the sensor sees return
// (the first hit along each ray); a ray that hits the car above car_silent_above_m ends there
// without a return.
Scan scan(const Car& car,
          const std::vector<Block>& blocks = {},
          double az_step_deg = 0.2,
          const Surroundings& around = {}) {
    Scan s;
    const Eigen::Vector3d o(0.0, 0.0, kSensorZ);
    const int steps = static_cast<int>(std::lround(360.0 / az_step_deg));
    for (const double e : hdl32_elevations()) {
        for (int k = 0; k < steps; ++k) {
            const double az = k * az_step_deg * kPi / 180.0;
            const Eigen::Vector3d d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az),
                                    std::sin(e));
            double t = around.buildings ? around.wall_m / std::cos(e)  // the buildings' wall
                                        : std::numeric_limits<double>::infinity();
            bool is_car = false;
            if (d.z() < 0.0) t = std::min(t, -kSensorZ / d.z());  // the road
            if (const auto tc = hit_car(o, d, car); tc && *tc < t) {
                t = *tc;
                is_car = true;
            }
            for (const Block& b : blocks) {
                if (const auto tb = test::hit_box(o, d, b.lo, b.hi); tb && *tb < t) {
                    t = *tb;
                    is_car = false;
                }
            }
            const Eigen::Vector3d p = o + t * d;
            if (p.z() > 30.0 || !(t <= around.max_range_m)) continue;
            if (is_car && p.z() > around.car_silent_above_m) continue;
            test::add_return(s.cloud, s.labels, p,
                             is_car ? std::optional(core::ClassId::kCar) : std::nullopt);
            if (is_car) s.car.push_back(p);
        }
    }
    return s;
}

Scan scan(const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi,
          const std::vector<Block>& blocks = {}) {
    return scan(car_from_corners(lo, hi), blocks);
}

// The single-frame box of a car from a scan.
// The beams above the car read (boxes.read_beams_above) or not.
core::Box3 box_of(const Scan& s, core::ClassId class_id, bool read_above) {
    BoxesConfig config;
    config.beams.read_above = read_above;
    FrameContext f;
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground::build_ground_model(s.cloud, s.labels, {});
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(lidar_beams(s.cloud, T_vehicle_lidar, config.beams));
    TrackPoints t;
    t.id = 1;
    t.class_id = class_id;
    t.frames.push_back({0, s.car});
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{t}, std::vector<FrameContext>{f},
                                          config, *completer);
    EXPECT_EQ(r.tracks.size(), 1U);
    return r.tracks.at(0).boxes.at(0).box;
}

// The vehicle-frame height at which the lowest beam of the 32 above z passes at range x.
double beam_above(double x, double z) {
    for (const double e : hdl32_elevations()) {
        const double at = kSensorZ + x * std::tan(e);
        if (at > z + 0.01) return at;
    }
    return std::numeric_limits<double>::infinity();
}

TEST(Beams, ElevationsOfASimulated32BeamSensorAreRecovered) {
    const Scan s = scan({28.0, -0.9, 0.0}, {32.6, 0.9, 1.6});
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    const std::vector<double> found = estimate_beam_elevations(s.cloud, T_vehicle_lidar, {});
    // The beams with returns beyond the 8 m the estimate starts at: the steeper ones hit the
    // road nearer.
    std::vector<double> truth;
    for (const double e : hdl32_elevations())
        if (e > std::atan2(-kSensorZ, 8.0)) truth.push_back(e);
    ASSERT_EQ(truth.size(), 18U);
    ASSERT_EQ(found.size(), truth.size());
    for (std::size_t k = 0; k < truth.size(); ++k)
        EXPECT_NEAR(found[k], truth[k], 1e-4);
}

TEST(Height, TruncatedPriorMean) {
    // Interval wide around the prior: the prior's mean. Prior far below (above): just above
    // the lower (below the upper) bound, mu + sigma phi(a) / (1 - Phi(a)) with the inverse
    // Mills ratio at a = 4.706: 1.7 + 0.17 x 4.916 = 2.536 (and 1.7 - 0.17 x 4.340 = 0.962).
    EXPECT_NEAR(expected_height(1.0, 3.0, {1.7, 0.17}), 1.7, 1e-3);
    EXPECT_NEAR(expected_height(2.5, 3.0, {1.7, 0.17}), 2.536, 0.005);
    EXPECT_NEAR(expected_height(0.5, 1.0, {1.7, 0.17}), 0.962, 0.005);
    EXPECT_NEAR(expected_height(1.2, 1.4, {}), 1.3, 1e-9);  // no prior: the middle
    EXPECT_DOUBLE_EQ(expected_height(1.2, std::numeric_limits<double>::infinity(), {}), 1.2);
}

// A 4.6 x 1.8 x 1.6 m car 30 m ahead, driving away (its rear faces the sensor): only its rear
// face is seen, 1.8 m wide, and its highest return is 0.4 m under the roof, which falls between
// two beams. The length must run along the line of sight and the height be within 0.15 m.
TEST(SparseBeams, CarSeenEndOnFrom30mGetsItsYawAndHeight) {
    const Eigen::Vector3d lo(30.0, -0.9, 0.0), hi(34.6, 0.9, 1.6);
    const Scan s = scan(lo, hi);
    ASSERT_GT(s.car.size(), 20U);
    double top = 0.0;
    for (const Eigen::Vector3d& p : s.car)
        top = std::max(top, p.z());
    ASSERT_LT(top, 1.6 - 0.3);  // the roof itself is not seen
    FrameContext f;
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground::build_ground_model(s.cloud, s.labels, {});
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(lidar_beams(s.cloud, T_vehicle_lidar, {}));
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kCar;
    t.frames.push_back({0, s.car});
    const auto completer = completion::make_completer({});
    const BoxesResult r =
        interpret_boxes(std::vector<TrackPoints>{t}, std::vector<FrameContext>{f}, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    const core::Box3& b = r.tracks[0].boxes.at(0).box;
    const double yaw_gap = std::abs(std::remainder(b.heading_rad, kPi));
    EXPECT_LT(yaw_gap, 5.0 * kPi / 180.0) << "heading " << b.heading_rad;
    EXPECT_NEAR(b.size.z(), 1.6, 0.15);
    EXPECT_NEAR(b.center.z() - 0.5 * b.size.z(), 0.0, 0.1);  // on the road
    EXPECT_NEAR(b.size.y(), 1.8, 0.2);
    EXPECT_GT(b.size.x(), 3.5);  // completed along the line of sight
}

// A 4.5 x 1.8 x 1.5 m car about 30 m from a simulated 32-beam sensor, seen from one side only,
// with the HDL-32E's azimuth steps at 10 Hz and 20 Hz (0.16 and 0.33 degrees). Known answers:
// the heading (mod 180 degrees) within 5 degrees and the height within 0.15 m, from one frame
// and from a short static track (a parked or waiting car the ego approaches at 4 m per frame
// along its own heading, 0: the road axis). The 5 degrees: at 30 m the face's returns lie 0.08
// to 0.17 m apart on two rings, and its ends are known to half a step, which tilts a 1.8 m face
// by at most atan(0.17 / 1.8) = 5.4 degrees.
struct ViewCase {
    const char* name;
    Car car;
    double az_step_deg;
};

std::ostream& operator<<(std::ostream& os, const ViewCase& c) {
    return os << c.name << " at " << c.az_step_deg << " deg";
}

constexpr double kDeg = kPi / 180.0;
const Eigen::Vector3d kCarSize(4.5, 1.8, 1.5);

std::vector<ViewCase> view_cases() {
    std::vector<ViewCase> cases;
    for (const double step : {0.16, 0.33}) {
        // Its rear face 30 m ahead: only the 1.8 m rear face returns.
        cases.push_back({"end_on", {{32.25, 0.0}, kCarSize, 0.0}, step});
        // The next lane, 3.5 m to the left: the rear face and a grazing strip of its side.
        cases.push_back({"end_on_next_lane", {{32.25, 3.5}, kCarSize, 0.0}, step});
        // Turned 15 degrees off the line of sight: the rear face and 1.2 m of the side.
        cases.push_back({"oblique_15", {{32.25, 0.0}, kCarSize, 15.0 * kDeg}, step});
        // Cross traffic waiting at a junction, broadside: only the 4.5 m side face returns.
        cases.push_back({"broadside", {{30.9, 0.0}, kCarSize, 90.0 * kDeg}, step});
    }
    return cases;
}

FrameContext frame_context(const Scan& s, double ego_x) {
    FrameContext f;
    f.T_world_vehicle = core::SE3::from_yaw(0.0, {ego_x, 0.0, 0.0});
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground::build_ground_model(s.cloud, s.labels, {});
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(lidar_beams(s.cloud, T_vehicle_lidar, {}));
    return f;
}

// The car's boxes when the ego stands at world x = 0, 4, ... (frames) and heads along +x.
BoxesResult boxes_of_approach(const ViewCase& c, int frames) {
    std::vector<FrameContext> contexts;
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kCar;
    for (int k = 0; k < frames; ++k) {
        const double ego_x = 4.0 * k;
        Car in_vehicle = c.car;
        in_vehicle.center.x() -= ego_x;
        const Scan s = scan(in_vehicle, {}, c.az_step_deg);
        contexts.push_back(frame_context(s, ego_x));
        t.frames.push_back({static_cast<std::size_t>(k), s.car});
    }
    const auto completer = completion::make_completer({});
    return interpret_boxes(std::vector<TrackPoints>{t}, contexts, {}, *completer);
}

class PartialView : public ::testing::TestWithParam<ViewCase> {};

void expect_yaw_and_height(const BoxesResult& r, const ViewCase& c) {
    ASSERT_EQ(r.tracks.size(), 1U);
    ASSERT_FALSE(r.tracks[0].boxes.empty());
    for (const auto& tb : r.tracks[0].boxes) {
        const core::Box3& b = tb.box;
        const double yaw_gap = std::abs(std::remainder(b.heading_rad - c.car.yaw_rad, kPi));
        EXPECT_LT(yaw_gap, 5.0 * kDeg) << "heading " << b.heading_rad / kDeg << " deg";
        EXPECT_NEAR(b.size.z(), c.car.size.z(), 0.15);
        EXPECT_GT(b.size.x(), b.size.y());  // length and width agree with the yaw
    }
}

TEST_P(PartialView, OneFrameGetsTheYawAndHeight) {
    expect_yaw_and_height(boxes_of_approach(GetParam(), 1), GetParam());
}

TEST_P(PartialView, ShortStaticTrackGetsTheYawAndHeight) {
    const BoxesResult r = boxes_of_approach(GetParam(), 3);
    ASSERT_EQ(r.counts.static_tracks, 1U);
    expect_yaw_and_height(r, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Car30m,
                         PartialView,
                         ::testing::ValuesIn(view_cases()),
                         [](const ::testing::TestParamInfo<ViewCase>& p) {
                             return std::string(p.param.name) +
                                    (p.param.az_step_deg < 0.2 ? "_10Hz" : "_20Hz");
                         });

// Far, sparse single-face views (10-30 returns on one ring at 50-80 m, one frame, the ego heading
// along +x: the road's direction says "along x"). Known answers: the heading (mod 180 degrees)
// within 5 degrees (the face's returns lie on one ring: its direction is known to the range
// noise over metres), the length along it, and the box pushed away from the sensor behind the
// visible face (its centre within 0.3 m of the truth along the line of sight: the unseen part
// lies beyond the face).
struct FarCase {
    const char* name;
    Car car;
    std::vector<Block> occluders;
    std::size_t min_returns, max_returns;
};

std::ostream& operator<<(std::ostream& os, const FarCase& c) {
    return os << c.name;
}

std::vector<FarCase> far_cases() {
    std::vector<FarCase> cases;
    // Driving away 60 m ahead: only its 1.8 m rear face returns, on one ring.
    cases.push_back({"end_on_60m", {{62.25, 0.0}, kCarSize, 0.0}, {}, 8, 30});
    // The same 75 m ahead in the next lane.
    cases.push_back({"end_on_75m_next_lane", {{77.25, 3.5}, kCarSize, 0.0}, {}, 5, 30});
    // Broadside 70 m ahead (parked across a side street), a wall 30 m nearer hiding 1.5 m of its
    // side: 3 m of side face returns, less than a car's length but no car is that wide, so it
    // is the length; the road's direction (x) is wrong here.
    cases.push_back({"broadside_70m_partly_hidden",
                     {{70.0, 0.0}, kCarSize, 90.0 * kDeg},
                     {{{40.0, -3.0, 0.0}, {41.0, -0.44, 3.0}}},
                     10,
                     30});
    // Parked nose-in across the road, 33 m to the left (its length along the line of sight),
    // seen through a 0.4 m gap between two vans 20 m away: only a patch of its rear face by
    // its corner returns (0.3 m wide in the fit). Both hypotheses' faces fall short past the
    // cap, so the flat cap costs them alike and the road's term (x) would turn it across (fails
    // so); a 1.8 m face is likelier to show 0.3 m than a 4.5 m one (axis_choice.hpp, the
    // partial-view tie-break), so the squarely seen patch is the width.
    cases.push_back(
        {"corner_patch_across_the_road_33m",
         {{5.0, 35.25}, kCarSize, 90.0 * kDeg},
         {{{-3.0, 19.5, 0.0}, {2.44, 20.5, 3.0}}, {{2.85, 19.5, 0.0}, {9.0, 20.5, 3.0}}},
         8,
         40});
    return cases;
}

class FarSparseView : public ::testing::TestWithParam<FarCase> {};

TEST_P(FarSparseView, OneFaceGetsTheYawAndIsPushedAwayFromTheSensor) {
    const FarCase& c = GetParam();
    const Scan s = scan(c.car, c.occluders, 0.16, {.max_range_m = 1000.0, .wall_m = 120.0});
    ASSERT_GE(s.car.size(), c.min_returns);
    ASSERT_LE(s.car.size(), c.max_returns);
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kCar;
    t.frames.push_back({0, s.car});
    const auto completer = completion::make_completer({});
    const BoxesResult r =
        interpret_boxes(std::vector<TrackPoints>{t},
                        std::vector<FrameContext>{frame_context(s, 0.0)}, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    const core::Box3& b = r.tracks[0].boxes.at(0).box;
    const double yaw_gap = std::abs(std::remainder(b.heading_rad - c.car.yaw_rad, kPi));
    EXPECT_LT(yaw_gap, 5.0 * kDeg) << "heading " << b.heading_rad / kDeg << " deg";
    EXPECT_GT(b.size.x(), b.size.y());
    const Eigen::Vector2d los = c.car.center.normalized();
    EXPECT_NEAR((b.center.head<2>() - c.car.center).dot(los), 0.0, 0.3)
        << "centre " << b.center.transpose();
}

INSTANTIATE_TEST_SUITE_P(SparseFar,
                         FarSparseView,
                         ::testing::ValuesIn(far_cases()),
                         [](const ::testing::TestParamInfo<FarCase>& p) { return p.param.name; });

// A car 100 m ahead seen by 3 returns of its rear face, the ego heading 40 degrees in the world
// frame: under min_fit_points returns have no shape, and the world's x axis says nothing of the
// car, so its length follows the road (the ego's heading), not the world's axes.
TEST(SparseBeams, FewPointCarFollowsTheRoadNotTheWorldAxes) {
    FrameContext f;
    f.T_world_vehicle = core::SE3::from_yaw(40.0 * kDeg, {5.0, -3.0, 0.0});
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kCar;
    t.frames.push_back({0, {{100.0, -0.6, 0.5}, {100.02, 0.0, 0.5}, {100.0, 0.6, 0.5}}});
    const auto completer = completion::make_completer({});
    const BoxesResult r =
        interpret_boxes(std::vector<TrackPoints>{t}, std::vector<FrameContext>{f}, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    ASSERT_EQ(r.counts.few_point_fits, 1U);
    const core::Box3& b = r.tracks[0].boxes.at(0).box;
    EXPECT_LT(std::abs(std::remainder(b.heading_rad, kPi)), 1.0 * kDeg)
        << "heading " << b.heading_rad / kDeg << " deg";
    EXPECT_GT(b.size.x(), b.size.y());
}

// A car parked beside a wall on a 0.5 m plinth, 15 m ahead and 2 m to the left: the cells beside
// the car hold the plinth's and the wall's lowest returns, none of the road (the car shadows it).
// The box sits on the road, not on the plinth.
TEST(SparseBeams, BoxBesideAWallSitsOnTheRoad) {
    const Eigen::Vector3d lo(15.0, 1.1, 0.0), hi(19.6, 2.9, 1.5);
    const std::vector<Block> wall{{{5.0, 3.0, 0.0}, {40.0, 4.0, 0.5}},   // plinth
                                  {{5.0, 3.6, 0.5}, {40.0, 4.0, 6.0}}};  // wall on it
    const Scan s = scan(lo, hi, wall);
    ASSERT_GT(s.car.size(), 50U);
    FrameContext f;
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground::build_ground_model(s.cloud, s.labels, {});
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(lidar_beams(s.cloud, T_vehicle_lidar, {}));
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kCar;
    t.frames.push_back({0, s.car});
    const auto completer = completion::make_completer({});
    const BoxesResult r =
        interpret_boxes(std::vector<TrackPoints>{t}, std::vector<FrameContext>{f}, {}, *completer);
    ASSERT_EQ(r.tracks.size(), 1U);
    const core::Box3& b = r.tracks[0].boxes.at(0).box;
    EXPECT_NEAR(b.center.z() - 0.5 * b.size.z(), 0.0, 0.05);
    // The roof falls between two beams 0.35 m apart at 15 m; the class prior (1.71 m) pulls the
    // height into the upper part of that gap.
    EXPECT_NEAR(b.size.z(), 1.5, 0.2);
}

// A 4.6 x 1.8 x 1.6 m car 15 m ahead, driving away, whose upper 0.45 m (the rear window and
// the roof) send nothing back, in front of buildings. The beam above the highest return hits
// the glass below the roof; it is silent where the same beam returns from the buildings just
// beside the car, so it is no ceiling, and the height comes from the class prior and the next
// beams above, which go on to the buildings.
TEST(SparseBeams, CarUnderABeamThatHitsGlassGetsItsHeight) {
    const Eigen::Vector3d lo(15.0, -0.9, 0.0), hi(19.6, 0.9, 1.6);
    const Scan s = scan(car_from_corners(lo, hi), {}, 0.2, {true, 120.0, 1.15});
    ASSERT_GT(s.car.size(), 30U);
    double top = 0.0;
    for (const Eigen::Vector3d& p : s.car)
        top = std::max(top, p.z());
    // The beam above the highest return meets the car below its roof: it hit the glass.
    ASSERT_LT(beam_above(15.0, top), 1.6);
    EXPECT_NEAR(box_of(s, core::ClassId::kCar, true).size.z(), 1.6, 0.15);
    // Without reading the beams above, the silent beam over the glass cuts the height.
    EXPECT_LT(box_of(s, core::ClassId::kCar, false).size.z(), beam_above(15.0, top));
}

// A LiDAR mounted upside down (Argoverse 2's lower one) 1.5 m up, beams at -4, -2, 0, +2 and +4
// degrees in its own frame, and a return 20 m ahead at 1.0 m: in its frame the return lies at
// +1.43 degrees, and the beam above it in the vehicle frame is its 0-degree beam (1.5 m up at
// 20 m), not its +2-degree one (0.80 m, below the return). Every beam returns from 100 m.
TEST(Beams, AboveIsUpInTheVehicleFrameOnAnUpsideDownLidar) {
    LidarBeams l;
    l.T_vehicle_lidar =
        core::SE3(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                  Eigen::Vector3d(0.0, 0.0, 1.5));
    for (const double deg : {-4.0, -2.0, 0.0, 2.0, 4.0})
        l.elevations_rad.push_back(deg * kPi / 180.0);
    l.farthest_m.assign(l.elevations_rad.size() * kAzimuthBins, 100.0F);
    const Eigen::Vector3d p(20.0, 0.0, 1.0);
    const std::vector<Eigen::Vector3d> object{p};
    BeamConfig config;
    config.read_above = true;
    const BeamCeiling c = beam_ceiling(p, object, std::vector<LidarBeams>{l}, config);
    EXPECT_NEAR(c.passed_z, 1.5, 1e-6);
    l.T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, 0.5});  // upright, 0.5 m up
    // Upright: p at +1.43 degrees again, the beam above is +2 degrees: 0.5 + 20 tan 2 = 1.198.
    EXPECT_NEAR(beam_ceiling(p, object, std::vector<LidarBeams>{l}, config).passed_z,
                0.5 + 20.0 * std::tan(2.0 * kPi / 180.0), 1e-6);
    // The flip holds whether or not the beams above are read.
    l.T_vehicle_lidar =
        core::SE3(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                  Eigen::Vector3d(0.0, 0.0, 1.5));
    EXPECT_NEAR(beam_ceiling(p, object, std::vector<LidarBeams>{l}, BeamConfig{}).passed_z, 1.5,
                1e-6);
}

// The height likelihood's steps: a factor of 1 changes nothing, 0 is a hard ceiling, and one
// in between lands between the two.
TEST(Height, StepsBetweenNoBoundAndAHardOne) {
    const HeightPrior prior{1.7, 0.17};
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<HeightStep> none{{1.7, 1.0}}, hard{{1.7, 0.0}}, half{{1.7, 0.5}};
    EXPECT_NEAR(expected_height(1.2, inf, none, prior), expected_height(1.2, inf, prior), 1e-9);
    EXPECT_NEAR(expected_height(1.2, inf, hard, prior), expected_height(1.2, 1.7, prior), 1e-9);
    // Half the weight above the prior's mean: (0.5 (1.7 - 0.136) + 0.5 x 0.5 (1.7 + 0.136))
    // / 0.75 = 1.655 (the half-normal means are 1.7 -+ 0.17 sqrt(2 / pi)).
    EXPECT_NEAR(expected_height(1.2, inf, half, prior), 1.655, 0.005);
}

}  // namespace
}  // namespace zopp::boxes
