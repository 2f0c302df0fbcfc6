// SPDX-License-Identifier: MIT
#include "zopp/core/point_cloud.hpp"

#include <gtest/gtest.h>

namespace zopp::core {
namespace {

TEST(PointCloud, XyzViewsTheRecord) {
    PointCloud cloud;
    cloud.points.push_back({1.0F, 2.0F, 3.0F, 0.5F});
    EXPECT_EQ(cloud.xyz(0), Eigen::Vector3f(1.0F, 2.0F, 3.0F));
}

TEST(PointCloud, FirstNonFinite) {
    std::vector<PointXYZI> points(5, PointXYZI{1.0F, 1.0F, 1.0F, 1.0F});
    EXPECT_EQ(first_non_finite(points), 5U);
    points[3].intensity = std::numeric_limits<float>::infinity();
    EXPECT_EQ(first_non_finite(points), 3U);
    points[1].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(first_non_finite(points), 1U);
}

}  // namespace
}  // namespace zopp::core
