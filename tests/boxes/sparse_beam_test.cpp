// SPDX-License-Identifier: MIT
// Boxes from a simulated 32-beam spinning LiDAR (beams 1.33 degrees apart from -30.67 to +10.67,
// as nuScenes' HDL-32E, 1.84 m up): ray-cast returns from a car, the road and a ring of
// buildings, so that the beams are estimated from the cloud as on a real sensor. Known answers:
// the beam elevations; a car seen end-on from 30 m gets its length along the line of sight and
// a height within 0.15 m although its roof falls between two beams.
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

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

// Ray (from the sensor) against an upright box: the entry distance, if it hits.
std::optional<double> hit_box(const Eigen::Vector3d& o,
                              const Eigen::Vector3d& d,
                              const Eigen::Vector3d& lo,
                              const Eigen::Vector3d& hi) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-12) {
            if (o[a] < lo[a] || o[a] > hi[a]) return std::nullopt;
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (t0 > t1 || t0 <= 0.0) return std::nullopt;
    return t0;
}

struct Scan {
    std::vector<core::PointXYZI> cloud;
    std::vector<core::PointLabel> labels;
    std::vector<Eigen::Vector3d> car;
};

struct Block {
    Eigen::Vector3d lo, hi;
};

// One revolution (0.2 degrees in azimuth) of the sensor at (0, 0, 1.84) over a flat road, an
// axis-aligned car box [lo, hi], unlabelled blocks (walls) and buildings 60 m away, 30 m tall.
Scan scan(const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi,
          const std::vector<Block>& blocks = {}) {
    Scan s;
    const Eigen::Vector3d o(0.0, 0.0, kSensorZ);
    for (const double e : hdl32_elevations()) {
        for (int k = 0; k < 1800; ++k) {
            const double az = k * 0.2 * kPi / 180.0;
            const Eigen::Vector3d d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az),
                                    std::sin(e));
            double t = 60.0 / std::cos(e);  // the buildings' wall
            bool car = false;
            if (d.z() < 0.0) t = std::min(t, -kSensorZ / d.z());  // the road
            if (const auto tc = hit_box(o, d, lo, hi); tc && *tc < t) {
                t = *tc;
                car = true;
            }
            for (const Block& b : blocks) {
                if (const auto tb = hit_box(o, d, b.lo, b.hi); tb && *tb < t) {
                    t = *tb;
                    car = false;
                }
            }
            const Eigen::Vector3d p = o + t * d;
            if (p.z() > 30.0) continue;
            s.cloud.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()), 0.0F});
            core::PointLabel l;
            if (car) {
                l.class_id = static_cast<std::uint16_t>(core::ClassId::kCar);
                l.instance_id = 1;
                s.car.push_back(p);
            }
            s.labels.push_back(l);
        }
    }
    return s;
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
    f.lidars.push_back({T_vehicle_lidar, estimate_beam_elevations(s.cloud, T_vehicle_lidar, {})});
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
    f.lidars.push_back({T_vehicle_lidar, estimate_beam_elevations(s.cloud, T_vehicle_lidar, {})});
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

}  // namespace
}  // namespace zopp::boxes
