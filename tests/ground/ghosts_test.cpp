// SPDX-License-Identifier: MIT
// Ghost returns below the road (zopp/ground/ghosts.hpp): known answers.
#include "zopp/ground/ghosts.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "zopp/ground/ground_model.hpp"

namespace zopp::ground {
namespace {

// A flat road 1.8 m below the origin out to 40 m, in rings 0.5 m apart (a sparse far field),
// a wall beside it at y = 8 and two lone reflections far below the road beside the wall (the
// nuScenes seq11 case: 7-11 m below the road at 20-27 m, with fewer than 3 non-empty
// neighbours, which the 3 x 3 pit test skips).
std::vector<core::PointXYZI> road_with_ghosts() {
    std::vector<core::PointXYZI> p;
    for (double r = 3.0; r <= 40.0; r += 0.5)
        for (double a = 0.0; a < 2.0 * 3.14159; a += 0.01) {
            const double x = r * std::cos(a), y = r * std::sin(a);
            if (y < 7.5) p.push_back({static_cast<float>(x), static_cast<float>(y), -1.8F, 0.F});
        }
    for (double x = -40.0; x <= 40.0; x += 0.3)
        for (double z = 0.5; z <= 3.0; z += 0.5)
            p.push_back({static_cast<float>(x), 8.2F, static_cast<float>(-1.8 + z), 0.F});
    p.push_back({-22.5F, 11.5F, -11.5F, 0.F});
    p.push_back({-27.5F, 11.4F, -8.5F, 0.F});
    return p;
}

TEST(Ghosts, LoneReturnsFarBelowTheRoadDoNotPullTheGroundDown) {
    const std::vector<core::PointXYZI> points = road_with_ghosts();
    const GroundModel g = build_ground_model(points, GroundConfig{});
    ASSERT_FALSE(g.empty());
    for (const double x : {-25.0, -10.0, 0.0, 10.0, 25.0})
        for (const double y : {-5.0, 0.0, 5.0})
            EXPECT_NEAR(g.ground_height_m(x, y), -1.8, 0.1) << "at " << x << ", " << y;
}

TEST(Ghosts, ARoadFallingAtTheSteepestGradeIsKept) {
    // 15 % down along x, nothing else: every cell lies on the cone's edge or above it.
    GhostCone cone{-50.0, -2.0, 1.0, 0.15, 0.15};
    const std::size_t nx = 100, ny = 4;
    std::vector<float> z(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            const double x = cone.x0_m + (static_cast<double>(i) + 0.5);
            z[j * nx + i] = static_cast<float>(-1.8 - 0.15 * std::abs(x));
        }
    const std::vector<float> before = z;
    drop_ghosts(z, nx, ny, cone);
    EXPECT_EQ(z, before);
    z[10] = -12.0F;  // one ghost 40 m out, 4 m below that road
    drop_ghosts(z, nx, ny, cone);
    EXPECT_TRUE(std::isnan(z[10]));
}

}  // namespace
}  // namespace zopp::ground
