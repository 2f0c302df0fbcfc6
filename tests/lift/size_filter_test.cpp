// SPDX-License-Identifier: MIT
// Depth-size consistency (size_filter.hpp), known answers: a pedestrian's mask that also holds a
// wall 20 m behind it loses the wall; a 10 m truck seen obliquely from 12 m keeps its far end;
// classes without a bound (poles) are never filtered.
#include "zopp/lift/size_filter.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace zopp::lift {
namespace {

const Eigen::Vector3f kViewpoint(0.0F, 0.0F, 1.6F);

// A vertical patch of points at (x, y0..y1, z0..z1), `cols` x `rows`.
void patch(std::vector<Eigen::Vector3f>& pts,
           std::vector<std::int32_t>& labels,
           std::int32_t label,
           float x,
           float y0,
           float y1,
           float z0,
           float z1,
           int cols,
           int rows) {
    const auto f = [](int v) { return static_cast<float>(v); };
    for (int c = 0; c < cols; ++c)
        for (int r = 0; r < rows; ++r) {
            pts.emplace_back(x + 0.01F * f(c), y0 + (y1 - y0) * f(c) / f(cols - 1),
                             z0 + (z1 - z0) * f(r) / f(rows - 1));
            labels.push_back(label);
        }
}

TEST(SizeFilter, WallBehindAPedestrianIsRejected) {
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::int32_t> labels;
    patch(pts, labels, 0, 13.0F, -0.25F, 0.25F, 0.2F, 1.8F, 4, 5);  // the pedestrian
    // The wall at 34 m, seen through the same mask: the pedestrian's angular extent there.
    patch(pts, labels, 1, 34.0F, -0.6F, 0.6F, 1.9F, 2.9F, 6, 3);
    std::vector<std::uint8_t> rejected;
    SizeFilterWorkspace ws;
    const std::size_t n =
        reject_oversized_clusters(pts, labels, 2, kViewpoint,
                                  max_class_extent(core::ClassId::kPedestrian), 1.5, rejected, ws);
    EXPECT_EQ(n, 1U);
    ASSERT_EQ(rejected.size(), 2U);
    EXPECT_EQ(rejected[0], 0);
    EXPECT_EQ(rejected[1], 1);
    // Unbounded classes: nothing is rejected.
    EXPECT_EQ(reject_oversized_clusters(pts, labels, 2, kViewpoint,
                                        max_class_extent(core::ClassId::kPole), 1.5, rejected, ws),
              0U);
}

TEST(SizeFilter, FarEndOfAnObliqueTruckIsKept) {
    // A 4.0 m tall truck side from (12, 2) to (19, 9): the near end sets the angle, the far end
    // is 1.6 times as far; its own cluster.
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::int32_t> labels;
    for (int i = 0; i <= 20; ++i) {
        const float t = static_cast<float>(i) / 20.0F;
        for (int r = 0; r < 6; ++r) {
            pts.emplace_back(12.0F + 7.0F * t, 2.0F + 7.0F * t,
                             0.3F + 0.74F * static_cast<float>(r));
            labels.push_back(t < 0.5F ? 0 : 1);
        }
    }
    std::vector<std::uint8_t> rejected;
    SizeFilterWorkspace ws;
    EXPECT_EQ(reject_oversized_clusters(pts, labels, 2, kViewpoint,
                                        max_class_extent(core::ClassId::kTruck), 1.5, rejected, ws),
              0U);
}

TEST(SizeFilter, NoiseAndEmptyInstances) {
    std::vector<Eigen::Vector3f> pts{{10, 0, 1}, {30, 0, 1}};
    std::vector<std::int32_t> labels{-1, -1};
    std::vector<std::uint8_t> rejected;
    SizeFilterWorkspace ws;
    EXPECT_EQ(reject_oversized_clusters(pts, labels, 0, kViewpoint,
                                        max_class_extent(core::ClassId::kCar), 1.5, rejected, ws),
              0U);
    EXPECT_TRUE(rejected.empty());
}

}  // namespace
}  // namespace zopp::lift
