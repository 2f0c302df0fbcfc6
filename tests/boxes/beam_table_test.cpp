// SPDX-License-Identifier: MIT
// The sensor's beam table (sequence.json's beam_elevations_deg, boxes/beams.hpp
// beams_with_table). Known answers: a 3 m tall vehicle 10 m from a simulated HDL-32E (32 beams
// 4/3 degree apart from -30.67 to +10.67, 1.84 m up) in an open place: the beams above +5.33
// degrees see only the sky, so none of them returns anything and the frame's returns cannot
// show they exist. Its highest return is on the +5.33 beam (2.79 m up at its front face); the
// +6.67 beam passes 3 cm over its roof. With the table the top lies between the two and the
// height comes out within 0.15 m, reading the beams above or not; without it no beam above is
// known and the class prior truncated at the highest return decides (0.7 m too tall).
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "support/ray_box.hpp"
#include "support/simulated_return.hpp"
#include "zopp/boxes/beams.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/completion/completion.hpp"
#include "zopp/io/lidar_models.hpp"

namespace zopp::boxes {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSensorZ = 1.84;

// The HDL-32E table the nuScenes converter writes (io/lidar_models.hpp), in radians.
std::vector<double> hdl32e_table_rad() {
    std::vector<double> e = io::hdl32e_beam_elevations_deg();
    for (double& v : e)
        v *= kPi / 180.0;
    return e;
}

struct Scan {
    std::vector<core::PointXYZI> cloud;
    std::vector<core::PointLabel> labels;
    std::vector<Eigen::Vector3d> vehicle;
};

// One revolution (0.2-degree azimuth steps) over a flat road to 120 m and one upright box
// [lo, hi]; nothing else: a ray that misses both goes to the sky.
Scan scan(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    Scan s;
    const Eigen::Vector3d o(0.0, 0.0, kSensorZ);
    for (const double e : hdl32e_table_rad()) {
        for (int k = 0; k < 1800; ++k) {
            const double az = k * 0.2 * kPi / 180.0;
            const Eigen::Vector3d d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az),
                                    std::sin(e));
            double t = d.z() < 0.0 ? -kSensorZ / d.z() : std::numeric_limits<double>::infinity();
            const auto tv = test::hit_box(o, d, lo, hi);
            const bool on_vehicle = tv && *tv < t;
            if (on_vehicle) t = *tv;
            if (!(t <= 120.0)) continue;
            const Eigen::Vector3d p = o + t * d;
            test::add_return(
                s.cloud, s.labels, p,
                on_vehicle ? std::optional(core::ClassId::kOtherVehicle) : std::nullopt);
            if (on_vehicle) s.vehicle.push_back(p);
        }
    }
    return s;
}

// The single-frame box's height, the LiDAR's beams from the scan and the table (may be empty).
double height_of(const Scan& s, const std::vector<double>& table_rad, bool read_above) {
    BoxesConfig config;
    config.beams.read_above = read_above;
    FrameContext f;
    f.sensor_vehicle = {0.0, 0.0, kSensorZ};
    f.ground = ground::build_ground_model(s.cloud, s.labels, {});
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    f.lidars.push_back(lidar_beams(s.cloud, T_vehicle_lidar, config.beams, table_rad));
    TrackPoints t;
    t.id = 1;
    t.class_id = core::ClassId::kOtherVehicle;
    t.frames.push_back({0, s.vehicle});
    const auto completer = completion::make_completer({});
    const BoxesResult r = interpret_boxes(std::vector<TrackPoints>{t}, std::vector<FrameContext>{f},
                                          config, *completer);
    EXPECT_EQ(r.tracks.size(), 1U);
    return r.tracks.at(0).boxes.at(0).box.size.z();
}

const Eigen::Vector3d kLo(10.2, -1.25, 0.0), kHi(18.2, 1.25, 3.0);

TEST(BeamTable, SkyBeamsAreKnownOnlyFromTheTable) {
    const Scan s = scan(kLo, kHi);
    const core::SE3 T_vehicle_lidar = core::SE3::from_yaw(0.0, {0.0, 0.0, kSensorZ});
    const std::vector<double> estimated = estimate_beam_elevations(s.cloud, T_vehicle_lidar, {});
    const std::vector<double> table = hdl32e_table_rad();
    ASSERT_FALSE(estimated.empty());
    EXPECT_LT(estimated.back(), table[27] + 1e-3);  // nothing above +5.33 degrees returned
    const std::vector<double> merged = beams_with_table(estimated, table);
    ASSERT_EQ(merged.size(), table.size());
    for (std::size_t k = 0; k < table.size(); ++k)
        EXPECT_NEAR(merged[k], table[k], 1e-4);
    // A table that does not fit the returns (another sensor's) is not used.
    std::vector<double> shifted = table;
    for (double& e : shifted)
        e += 0.5 * (table[1] - table[0]);
    EXPECT_EQ(beams_with_table(estimated, shifted), estimated);
    EXPECT_EQ(beams_with_table(estimated, {}), estimated);
}

TEST(BeamTable, TallVehicleWhoseTopBeamsSeeOnlySkyGetsItsHeight) {
    const Scan s = scan(kLo, kHi);
    ASSERT_GT(s.vehicle.size(), 50U);
    double top = 0.0;
    for (const Eigen::Vector3d& p : s.vehicle)
        top = std::max(top, p.z());
    ASSERT_LT(top, 2.85);  // the roof is not seen: the highest return is 0.2 m under it
    for (const bool read_above : {false, true}) {
        EXPECT_NEAR(height_of(s, hdl32e_table_rad(), read_above), 3.0, 0.15)
            << "read_above " << read_above;
        // Without the table: no beam above is known, the prior (3.2 +- 0.96 m) truncated at
        // the highest return gives more than 3.5 m.
        EXPECT_GT(height_of(s, {}, read_above), 3.5) << "read_above " << read_above;
    }
}

}  // namespace
}  // namespace zopp::boxes
