// SPDX-License-Identifier: MIT
// Depth-size consistency (size_filter.hpp), known answers: a pedestrian's mask that also holds a
// wall 20 m behind it loses the wall; a 10 m truck seen obliquely from 12 m keeps its far end;
// classes without a bound (poles) are never filtered. Depth-gap consistency
// (reject_clusters_behind): a wall 2 m behind a pedestrian at 13 m goes (the same angular size
// there, so the size filter keeps it); a cluster larger than the nearer one is the reference and
// stays; the truck's far end and unbounded classes stay.
#include "zopp/lift/size_filter.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace zopp::lift {
namespace {

const Eigen::Vector3f kViewpoint(0.0F, 0.0F, 1.6F);

// A 4.0 m tall truck side from (12, 2) to (19, 9), 21 columns x 6 rows: the near half cluster 0,
// the far half (from 3.5 m behind the near end) cluster 1.
void truck_side(std::vector<Eigen::Vector3f>& pts, std::vector<std::int32_t>& labels) {
    for (int i = 0; i <= 20; ++i) {
        const float t = static_cast<float>(i) / 20.0F;
        for (int r = 0; r < 6; ++r) {
            pts.emplace_back(12.0F + 7.0F * t, 2.0F + 7.0F * t,
                             0.3F + 0.74F * static_cast<float>(r));
            labels.push_back(t < 0.5F ? 0 : 1);
        }
    }
}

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

// split_clusters_wider_than: one DBSCAN cluster of three groups, 0.4 m, 1.0 m and 3 m apart;
// at a 1.5 m link the first two stay one piece and the third is its own, numbered by lowest
// index; noise stays noise; a cluster that fits is left as it was.
TEST(SplitWide, ClustersSplitIntoSingleLinkagePiecesAtTheLink) {
    const std::vector<Eigen::Vector3f> pts = {{10.0F, 0.0F, 1.0F}, {13.4F, 0.0F, 1.0F},
                                              {10.4F, 0.0F, 1.0F}, {11.4F, 0.0F, 1.0F},
                                              {20.0F, 0.0F, 1.0F}, {13.5F, 0.0F, 1.0F}};
    std::vector<std::int32_t> labels = {0, 0, 0, 0, -1, 0};
    SizeFilterWorkspace ws;
    EXPECT_EQ(split_clusters_wider_than(pts, labels, 1, 1.5, ws), 2);
    EXPECT_EQ(labels, (std::vector<std::int32_t>{0, 1, 0, 0, -1, 1}));
    std::vector<std::int32_t> fits = {0, -1, 0, 0, -1, -1};
    EXPECT_EQ(split_clusters_wider_than(pts, fits, 1, 1.5, ws), 1);
    EXPECT_EQ(fits, (std::vector<std::int32_t>{0, -1, 0, 0, -1, -1}));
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
    truck_side(pts, labels);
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

// The pedestrian's 10 returns at 13 m and 9 of a wall 2 m behind, seen through the rim of the
// same mask (the case of pedestrian 62 on the nuScenes box-hull keyframe, docs/lift.md).
void pedestrian_and_wall(std::vector<Eigen::Vector3f>& pts,
                         std::vector<std::int32_t>& labels,
                         int wall_cols) {
    patch(pts, labels, 0, 13.0F, -0.25F, 0.25F, 0.3F, 1.7F, 2, 5);
    patch(pts, labels, 1, 15.0F, 0.4F, 0.9F, 0.3F, 1.5F, wall_cols, 3);
}

TEST(DepthGap, WallTwoMetresBehindAPedestrianIsRejected) {
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::int32_t> labels;
    pedestrian_and_wall(pts, labels, 3);
    SizeFilterWorkspace ws;
    const ClassExtent ped = max_class_extent(core::ClassId::kPedestrian);
    std::vector<std::uint8_t> rejected;
    // The size filter cannot see it: the wall is only 1.15 x as far.
    EXPECT_EQ(reject_oversized_clusters(pts, labels, 2, kViewpoint, ped, 1.5, rejected, ws), 0U);
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint, ped, rejected, ws), 1U);
    EXPECT_EQ(rejected[0], 0);
    EXPECT_EQ(rejected[1], 1);
    // The labels' order does not matter: the wall as cluster 0.
    for (std::int32_t& l : labels)
        l = 1 - l;
    rejected.assign(2, 0U);
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint, ped, rejected, ws), 1U);
    EXPECT_EQ(rejected[0], 1);
    EXPECT_EQ(rejected[1], 0);
    // A car may be 6.4 m deep (its footprint's diagonal): the same two clusters stay.
    rejected.assign(2, 0U);
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint,
                                     max_class_extent(core::ClassId::kCar), rejected, ws),
              0U);
}

TEST(DepthGap, TheLargestClusterIsTheReferenceAndRejectedClustersAreNone) {
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::int32_t> labels;
    pedestrian_and_wall(pts, labels, 5);  // the wall has 15 points, the pedestrian 10
    SizeFilterWorkspace ws;
    const ClassExtent ped = max_class_extent(core::ClassId::kPedestrian);
    std::vector<std::uint8_t> rejected(2, 0U);
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint, ped, rejected, ws), 0U);
    // A small cluster far in front (a noisy mask's touch on something 11 m nearer) shadows
    // nothing: the largest cluster is the reference, and what lies in front of it stays.
    for (int i = 0; i < 5; ++i) {
        pts.emplace_back(2.0F + 0.05F * static_cast<float>(i), 0.0F, 1.0F);
        labels.push_back(2);
    }
    rejected.assign(3, 0U);
    EXPECT_EQ(reject_clusters_behind(pts, labels, 3, kViewpoint, ped, rejected, ws), 0U);
    // A nearer cluster the size filter already rejected is no reference.
    pts.clear();
    labels.clear();
    pedestrian_and_wall(pts, labels, 3);
    rejected = {1, 0};
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint, ped, rejected, ws), 0U);
    EXPECT_EQ(rejected[1], 0);
    // Unbounded classes (poles, signs): nothing.
    rejected.assign(2, 0U);
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint,
                                     max_class_extent(core::ClassId::kPole), rejected, ws),
              0U);
}

TEST(DepthGap, FarEndOfAnObliqueTruckIsKept) {
    // The truck side of FarEndOfAnObliqueTruckIsKept, split at its middle: the far half starts
    // 3.5 m behind the near one, well within a truck's 23 m.
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::int32_t> labels;
    truck_side(pts, labels);
    std::vector<std::uint8_t> rejected(2, 0U);
    SizeFilterWorkspace ws;
    EXPECT_EQ(reject_clusters_behind(pts, labels, 2, kViewpoint,
                                     max_class_extent(core::ClassId::kTruck), rejected, ws),
              0U);
}

}  // namespace
}  // namespace zopp::lift
