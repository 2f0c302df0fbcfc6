// SPDX-License-Identifier: MIT
// The ground model (zopp/ground/ground_model.hpp) on scenes with known answers.
#include "zopp/ground/ground_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "zopp/ground/surface_fit.hpp"

namespace zopp::ground {
namespace {

// A road rising 5 % along x (z = 0.05 x - 1.8: the vehicle frame's origin 1.8 m above it), a
// wall along y = +6 whose foot a parked car hides (returns only from 1.0 m up), a hedge along
// y = -6 (foliage from 0.4 m to 1.6 m, no ground under it: a foot within 0.3 m of the road,
// tol + max_slope x cell, would pass for a raised verge, as a kerb does) and a car 4.5 x 1.9 x 1.5
// m at x = 20, y = 3.5 whose footprint and a shadow behind it hold no ground return.
double road_z(double x) {
    return 0.05 * x - 1.8;
}

struct Scene {
    std::vector<core::PointXYZI> points;
    std::vector<std::uint8_t> is_car;
};

void add(Scene& s, double x, double y, double z, bool car = false) {
    s.points.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), 0.F});
    s.is_car.push_back(car ? 1 : 0);
}

Scene wall_hedge_scene(double road_max_x_m) {
    Scene s;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.02);
    auto in_car_or_shadow = [](double x, double y) {
        return x > 17.0 && x < 23.5 && y > 2.3 && y < 6.0;  // footprint and its shadow to the wall
    };
    for (double x = -30.0; x <= road_max_x_m; x += 0.4) {
        for (double y = -5.6; y <= 5.8; y += 0.4) {
            if (!in_car_or_shadow(x, y)) add(s, x, y, road_z(x) + noise(rng));
        }
        for (double z = 1.0; z <= 3.0; z += 0.3)
            add(s, x, 6.0, road_z(x) + z);          // wall
        for (double y = -7.0; y <= -6.0; y += 0.3)  // hedge
            for (double z = 0.4; z <= 1.6; z += 0.3)
                add(s, x, y, road_z(x) + z + noise(rng));
    }
    for (double x = 17.75; x <= 22.25; x += 0.25)  // the car's sides and roof
        for (double z = 0.3; z <= 1.5; z += 0.2) {
            add(s, x, 2.55, road_z(20.0) + z, true);
            add(s, x, 4.45, road_z(20.0) + z, true);
        }
    return s;
}

TEST(GroundModel, BoxBesideAWallSitsOnTheRoadNotOnTheWallsBase) {
    const Scene s = wall_hedge_scene(60.0);
    const GroundModel g = build_ground_model(s.points, GroundConfig{}, s.is_car);
    ASSERT_FALSE(g.empty());
    // The car's bottom: on the road under its centre, within 5 cm, though no return lies there.
    EXPECT_NEAR(g.ground_height_m(20.0, 3.5), road_z(20.0), 0.05);
    // Along the wall and the hedge the ground is the road, not their lowest returns.
    for (double x : {0.0, 10.0, 30.0, 45.0}) {
        EXPECT_NEAR(g.ground_height_m(x, 6.0), road_z(x), 0.08) << "wall at x " << x;
        EXPECT_NEAR(g.ground_height_m(x, -6.5), road_z(x), 0.08) << "hedge at x " << x;
        EXPECT_NEAR(g.ground_height_m(x, 0.0), road_z(x), 0.04) << "road at x " << x;
    }
}

TEST(GroundModel, CarPointsGivenAsCandidatesAreRejectedToo) {
    // Without the object mask (the lift stage's case: labels not known yet) the car's lowest
    // returns (0.3 m up) are not ground either.
    const Scene s = wall_hedge_scene(60.0);
    const GroundModel g = build_ground_model(s.points, GroundConfig{});
    EXPECT_NEAR(g.ground_height_m(20.0, 3.5), road_z(20.0), 0.06);
}

TEST(GroundModel, ValidAtEveryRange) {
    // Sparse far returns (one every 4 m) out to 180 m: the slope is followed there, and the edge
    // is held beyond the data.
    Scene s = wall_hedge_scene(40.0);
    for (double x = 44.0; x <= 180.0; x += 4.0)
        for (double y = -4.0; y <= 4.0; y += 4.0)
            add(s, x, y, road_z(x));
    const GroundModel g = build_ground_model(s.points, GroundConfig{});
    EXPECT_NEAR(g.ground_height_m(90.0, 1.0), road_z(90.0), 0.05);
    EXPECT_NEAR(g.ground_height_m(150.0, -2.0), road_z(150.0), 0.05);
    EXPECT_NEAR(g.ground_height_m(400.0, 0.0), road_z(180.0), 0.1);  // the edge is held
}

TEST(GroundModel, PitBelowTheRoadIsIgnored) {
    Scene s;
    for (double x = -10.0; x <= 10.0; x += 0.5)
        for (double y = -10.0; y <= 10.0; y += 0.5)
            add(s, x, y, 0.0);
    add(s, 3.2, 3.2, -2.0);  // a multipath return 2 m below the road
    const GroundModel g = build_ground_model(s.points, GroundConfig{});
    EXPECT_NEAR(g.ground_height_m(3.2, 3.2), 0.0, 1e-3);
    EXPECT_NEAR(g.ground_height_m(6.0, 3.2), 0.0, 1e-3);
}

TEST(GroundModel, EmptyInputGivesAnEmptyModel) {
    const std::vector<core::PointXYZI> none;
    const GroundModel g = build_ground_model(none, GroundConfig{});
    EXPECT_TRUE(g.empty());
    EXPECT_EQ(g.ground_height_m(1.0, 2.0), 0.0);
    const std::vector<core::PointXYZI> nan = {{NAN, 0.F, 0.F, 0.F}};
    EXPECT_TRUE(build_ground_model(nan, GroundConfig{}).empty());
}

TEST(SurfaceFit, LowerEnvelopeIsTheSlopeLimitedCone) {
    // One cell at z = 0 in a 5 x 1 row of empty cells: the envelope rises by the slope per cell.
    std::vector<float> z(5, NAN);
    z[0] = 0.0F;
    z[3] = 5.0F;  // far above the cone from cell 0: the cone wins
    const std::vector<float> e = lower_envelope(z, 5, 1, 0.1);
    for (std::size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(e[i], 0.1 * static_cast<double>(i), 1e-6);
}

TEST(SurfaceFit, PlaneFillIsExactOnAPlane) {
    const std::size_t nx = 12;
    const std::size_t ny = 9;
    std::vector<float> z(nx * ny);
    std::vector<std::uint8_t> keep(nx * ny, 0U);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            z[j * nx + i] = static_cast<float>(1.0 + 0.05 * static_cast<double>(i) -
                                               0.02 * static_cast<double>(j));
            keep[j * nx + i] = (i < 4 && j < 4) ? 1 : 0;  // only one corner is observed
        }
    const std::vector<float> f = fill_planes(z, keep, nx, ny, 6, 0.15);
    // Exact but for the ridge that levels one-line windows (0.1 % of the grade's pull).
    for (std::size_t k = 0; k < z.size(); ++k)
        EXPECT_NEAR(f[k], z[k], 2e-3) << k;
}

TEST(SurfaceFit, FillRadiusIsHowFarTheEvidenceLies) {
    // Same plane, only the corner i, j < 4 observed: a cell in it finds its 6 cells within a
    // half-width of 1-2 cells; from the far corner (11, 8) a half-width of 8 reaches only the
    // 4 kept cells of column 3, so 16 it is.
    const std::size_t nx = 12;
    const std::size_t ny = 9;
    std::vector<float> z(nx * ny, 0.0F);
    std::vector<std::uint8_t> keep(nx * ny, 0U);
    for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t i = 0; i < 4; ++i)
            keep[j * nx + i] = 1;
    std::vector<std::uint8_t> radius(nx * ny, 0U);
    const std::vector<float> f = fill_planes(z, keep, nx, ny, 6, 0.15, radius);
    EXPECT_LE(radius[1 * nx + 1], 2U);
    EXPECT_EQ(radius[8 * nx + 11], 16U);
    EXPECT_NEAR(f[8 * nx + 11], 0.0, 1e-6);
}

TEST(GroundModel, EvidenceRadiusGrowsPastTheLastReturns) {
    // A flat road seen out to 20 m (a return every 0.25 m), nothing beyond: at 5 m the height
    // comes from the cell's neighbours; at 60 m from a plane carried over 40 m.
    std::vector<core::PointXYZI> pts;
    for (double x = -20.0; x <= 20.0; x += 0.25)
        for (double y = -20.0; y <= 20.0; y += 0.25)
            if (std::hypot(x, y) <= 20.0)
                pts.push_back({static_cast<float>(x), static_cast<float>(y), -1.8F, 0.F});
    pts.push_back({60.0F, 0.0F, 5.0F, 0.F});  // a lone return far out: a wall, not ground
    const GroundModel g = build_ground_model(pts, GroundConfig{});
    EXPECT_LE(g.evidence_radius_m(5.0, 0.0), 2.0);
    EXPECT_GE(g.evidence_radius_m(60.0, 0.0), 32.0);
    EXPECT_NEAR(g.ground_height_m(60.0, 0.0), -1.8, 0.01);
    EXPECT_EQ(GroundModel{}.evidence_radius_m(0.0, 0.0), std::numeric_limits<double>::infinity());
}

TEST(SurfaceFit, HeightSpreadIsTheResidualThePlaneAndTheCarry) {
    // A level plane seen everywhere: the spread is the plane's own (5 cm). Cells in the window
    // alternating 0 and 1 m (a road ring and verges a metre up): the residual, 0.5 m. The
    // corner i, j < 4 alone observed: from the far cell (11, 8) the carry is the distance to the
    // corner's centroid (1.5, 1.5), sqrt(9.5^2 + 6.5^2) = 11.5 cells of 2 m, 2 % of 23 m.
    const std::size_t nx = 12;
    const std::size_t ny = 9;
    const PlaneSpread spread{2.0, 0.05, 0.02};
    std::vector<float> z(nx * ny, 0.0F);
    std::vector<std::uint8_t> keep(nx * ny, 1U);
    std::vector<std::uint8_t> radius(nx * ny, 0U), sd(nx * ny, 0U);
    (void)fill_planes(z, keep, nx, ny, 6, 0.15, radius, sd, spread);
    EXPECT_EQ(sd[4 * nx + 5], 5U);
    for (std::size_t k = 0; k < z.size(); ++k)
        z[k] = static_cast<float>((k + k / nx) % 2);
    (void)fill_planes(z, keep, nx, ny, 6, 0.15, radius, sd, spread);
    EXPECT_NEAR(sd[4 * nx + 5], 100.0 * std::hypot(0.5, 0.05), 2.0);
    std::fill(z.begin(), z.end(), 0.0F);
    std::fill(keep.begin(), keep.end(), std::uint8_t{0});
    for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t i = 0; i < 4; ++i)
            keep[j * nx + i] = 1;
    (void)fill_planes(z, keep, nx, ny, 6, 0.15, radius, sd, spread);
    EXPECT_NEAR(sd[8 * nx + 11], 100.0 * std::hypot(0.05, 0.02 * 2.0 * std::hypot(9.5, 6.5)), 1.0);
    EXPECT_LE(sd[1 * nx + 1], 7U);  // inside the corner: barely carried
}

}  // namespace
}  // namespace zopp::ground
