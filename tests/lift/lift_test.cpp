// SPDX-License-Identifier: MIT
// The lift library: Algorithm 1's two rectangle cases on hand-placed points, a near car in front
// of a far wall cleaned by the filter, DBSCAN against a brute-force reference, non-finite points,
// mask sizes, and results independent of the thread count.
#include "zopp/lift/lift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "zopp/lift/dbscan.hpp"
#include "zopp/lift/parallax_filter.hpp"
#include "zopp/lift/projection.hpp"

namespace zopp::lift {
namespace {

ParallaxFilterStats run_filter(const std::vector<MaskPoint>& points,
                               std::vector<std::uint8_t>& removed) {
    removed.assign(points.size(), 0U);
    ParallaxWorkspace workspace;
    return filter_mask_parallax(points, 320, 200, ParallaxFilterConfig{}, removed, workspace);
}

TEST(ParallaxFilter, SingleNearPointUsesThePseudoRightBoundary) {
    // One near point at (100, 100). Windows (k 15, steps 10 and 5) covering it hold it alone as
    // near point: case 2, rectangle from its column to the kernel's right edge, from its row down.
    const std::vector<MaskPoint> points = {
        {100.0F, 100.0F, 5.0F},   // near
        {103.0F, 104.0F, 10.0F},  // far, right of and below the near point: inside, removed
        {97.0F, 104.0F, 10.0F},   // far, left of the near point: outside
        {103.0F, 98.0F, 10.0F},   // far, above the near point: outside
    };
    std::vector<std::uint8_t> removed;
    const ParallaxFilterStats stats = run_filter(points, removed);
    EXPECT_EQ(removed, (std::vector<std::uint8_t>{0, 1, 0, 0}));
    EXPECT_GT(stats.rect_single_near, 0U);
    EXPECT_EQ(stats.rect_many_near, 0U);
    EXPECT_EQ(stats.points_removed, 1U);
}

TEST(ParallaxFilter, SeveralNearPointsBoundTheRectangleByTheirExtent) {
    const std::vector<MaskPoint> points = {
        {100.0F, 100.0F, 5.0F},   // near
        {106.0F, 102.0F, 5.2F},   // near (within 25% of the minimum)
        {103.0F, 103.0F, 10.0F},  // far, between the near columns, below the top: removed
        {109.0F, 103.0F, 10.0F},  // far, right of the near extent: kept (case 1)
        {103.0F, 99.0F, 10.0F},   // far, above the highest near point: kept
    };
    std::vector<std::uint8_t> removed;
    const ParallaxFilterStats stats = run_filter(points, removed);
    EXPECT_EQ(removed, (std::vector<std::uint8_t>{0, 0, 1, 0, 0}));
    EXPECT_GT(stats.rect_many_near, 0U);
}

TEST(ParallaxFilter, SmallDepthSpreadSplitsNothing) {
    // (max - min) / min = 0.2 <= 0.25: no window splits.
    const std::vector<MaskPoint> points = {
        {100.0F, 100.0F, 10.0F}, {103.0F, 103.0F, 12.0F}, {105.0F, 101.0F, 11.0F}};
    std::vector<std::uint8_t> removed;
    const ParallaxFilterStats stats = run_filter(points, removed);
    EXPECT_EQ(stats.windows_split, 0U);
    EXPECT_EQ(removed, (std::vector<std::uint8_t>{0, 0, 0}));
}

TEST(ParallaxFilter, RejectsNonPositiveKernel) {
    std::vector<std::uint8_t> removed(2, 0U);
    ParallaxWorkspace workspace;
    ParallaxFilterConfig config;
    config.step_v_px = 0;
    const std::vector<MaskPoint> points = {{1.0F, 1.0F, 1.0F}, {2.0F, 2.0F, 2.0F}};
    EXPECT_THROW((void)filter_mask_parallax(points, 10, 10, config, removed, workspace),
                 std::invalid_argument);
}

// A forward camera at the vehicle origin, 1.6 m up (OpenCV axes: x right = -y vehicle, y down =
// -z vehicle, z forward = +x vehicle).
core::CameraSensor front_camera(int width, int height, double f) {
    core::SE3 T_vehicle_camera;
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_vehicle_camera = core::SE3(R, Eigen::Vector3d(0, 0, 1.6));
    return {"FRONT",
            core::PinholeCamera(width, height, {f, f, (width - 1) / 2.0, (height - 1) / 2.0}),
            T_vehicle_camera};
}

// A near car face (x = 5 m) in front of a far wall (x = 15 m). The car's mask is the set of
// pixels whose whole area lies inside the car face's projection; wall points are everywhere on
// the wall (as a LiDAR higher than the camera sees them over and around the car), so many
// project into the car's mask: the parallax case of the paper's figure.
struct WallScene {
    core::CameraSensor camera = front_camera(640, 400, 400.0);
    std::vector<core::PointXYZI> points;
    std::size_t num_car = 0;
    std::vector<std::uint16_t> instance;
    std::vector<std::uint8_t> semantic;
    std::vector<core::MaskTrack> tracks;
    double mask_u_min = 1e9, mask_u_max = -1e9, mask_v_min = 1e9;

    WallScene() {
        for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.05)
            for (double z = 0.3; z <= 1.5 + 1e-9; z += 0.05)
                points.push_back({5.0F, static_cast<float>(y), static_cast<float>(z), 0.5F});
        num_car = points.size();
        for (double y = -4.0; y <= 4.0 + 1e-9; y += 0.1)
            for (double z = 0.0; z <= 4.0 + 1e-9; z += 0.1)
                points.push_back({15.0F, static_cast<float>(y), static_cast<float>(z), 0.2F});
        const core::PinholeCamera& m = camera.model;
        const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
        const Eigen::Vector2d top_left =
            *m.project(T_camera_vehicle * Eigen::Vector3d(5.0, 1.0, 1.5));
        const Eigen::Vector2d bottom_right =
            *m.project(T_camera_vehicle * Eigen::Vector3d(5.0, -1.0, 0.3));
        const int w = m.width_px();
        const int h = m.height_px();
        instance.assign(static_cast<std::size_t>(w * h), 0U);
        semantic.assign(static_cast<std::size_t>(w * h),
                        static_cast<std::uint8_t>(core::ClassId::kBuilding));
        for (int v = 0; v < h; ++v) {
            for (int u = 0; u < w; ++u) {
                if (u - 0.5 >= top_left.x() && u + 0.5 <= bottom_right.x() &&
                    v - 0.5 >= top_left.y() && v + 0.5 <= bottom_right.y()) {
                    const auto pixel = static_cast<std::size_t>(v * w + u);
                    instance[pixel] = 1;
                    mask_u_min = std::min(mask_u_min, u - 0.5);
                    mask_u_max = std::max(mask_u_max, u + 0.5);
                    mask_v_min = std::min(mask_v_min, v - 0.5);
                    semantic[pixel] = static_cast<std::uint8_t>(core::ClassId::kCar);
                }
            }
        }
        core::MaskTrack car;
        car.id = 1;
        car.class_id = core::ClassId::kCar;
        car.global_id = 7;
        tracks = {car};
    }
    [[nodiscard]] LiftCamera lift_camera() const { return {&camera, instance, semantic, tracks}; }
    [[nodiscard]] std::size_t wall_points_labeled_car(const LiftResult& r) const {
        std::size_t n = 0;
        for (std::size_t i = num_car; i < points.size(); ++i)
            n += r.labels[i].instance_id == 7 ? 1U : 0U;
        return n;
    }
    [[nodiscard]] std::size_t car_points_labeled_car(const LiftResult& r) const {
        std::size_t n = 0;
        for (std::size_t i = 0; i < num_car; ++i)
            n += r.labels[i].instance_id == 7 &&
                         r.labels[i].class_id == static_cast<std::uint16_t>(core::ClassId::kCar)
                     ? 1U
                     : 0U;
        return n;
    }
};

TEST(Lift, ParallaxFilterCleansFarWallPointsFromANearCarsMask) {
    const WallScene scene;
    const std::vector<LiftCamera> cameras = {scene.lift_camera()};
    LiftConfig config;
    config.dbscan_filter = false;  // the filter alone
    config.ground_filter = false;
    config.parallax_filter = false;
    const LiftResult before = lift_points(scene.points, cameras, config);
    config.parallax_filter = true;
    const LiftResult after = lift_points(scene.points, cameras, config);

    const std::size_t leaked = scene.wall_points_labeled_car(before);
    EXPECT_GT(leaked, 300U);  // the wall points behind the car are in its mask
    // The local rectangle spans the near points' extent, so a wall point in the mask's rim
    // beyond the outermost car column of its window stays (a column is 4 px wide here): all
    // others go.
    const std::size_t kept = scene.wall_points_labeled_car(after);
    EXPECT_LE(kept, leaked / 50);
    const core::SE3 T_camera_vehicle = scene.camera.T_vehicle_camera.inverse();
    for (std::size_t i = scene.num_car; i < scene.points.size(); ++i) {
        if (after.labels[i].instance_id != 7) continue;
        const core::PointXYZI& p = scene.points[i];
        const Eigen::Vector2d px =
            *scene.camera.model.project(T_camera_vehicle * Eigen::Vector3d(p.x, p.y, p.z));
        const bool rim = px.x() < scene.mask_u_min + 4.0 || px.x() > scene.mask_u_max - 4.0 ||
                         px.y() < scene.mask_v_min + 4.0;
        EXPECT_TRUE(rim) << px.transpose();
    }
    EXPECT_EQ(after.counts.parallax_removed, leaked - kept);
    EXPECT_GT(after.counts.parallax.rect_many_near, 0U);
    // The car itself loses nothing: every car point projects into the mask or onto its rim.
    EXPECT_EQ(scene.car_points_labeled_car(after), scene.car_points_labeled_car(before));
    EXPECT_GT(scene.car_points_labeled_car(after), scene.num_car * 8 / 10);
    // Removed wall points take no label from this camera (its semantic mask says car there).
    for (std::size_t i = scene.num_car; i < scene.points.size(); ++i) {
        if (after.labels[i].instance_id == 7) continue;  // the rim, checked above
        if (before.labels[i].instance_id == 7) {
            EXPECT_EQ(after.labels[i].class_id, 0U);
            EXPECT_EQ(after.labels[i].instance_id, 0U);
        } else {
            EXPECT_EQ(after.labels[i].class_id,
                      static_cast<std::uint16_t>(core::ClassId::kBuilding));
        }
    }
}

TEST(Lift, DbscanKeepsTheCarAndThreadCountDoesNotMatter) {
    const WallScene scene;
    const std::vector<LiftCamera> cameras = {scene.lift_camera()};
    LiftConfig config;  // defaults: filter and DBSCAN on
    // The wall points left in the mask's rim form a cluster of their own, 10 m behind the car:
    // keeping the largest cluster only drops them.
    config.dbscan_keep = ClusterKeep::kLargest;
    // The scene holds no ground return (a car face before a wall): the car's own rim points,
    // outside its mask, would be the only ground the model sees. The ground filter's tests are
    // GroundFilter* below.
    config.ground_filter = false;
    LiftResult one;
    LiftResult two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = lift_points(scene.points, cameras, config);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = lift_points(scene.points, cameras, config);
    }
    ASSERT_EQ(one.labels.size(), two.labels.size());
    for (std::size_t i = 0; i < one.labels.size(); ++i) {
        ASSERT_EQ(one.labels[i].class_id, two.labels[i].class_id) << i;
        ASSERT_EQ(one.labels[i].instance_id, two.labels[i].instance_id) << i;
    }
    EXPECT_EQ(scene.wall_points_labeled_car(one), 0U);
    EXPECT_GT(one.counts.dbscan_removed, 0U);
    EXPECT_GT(scene.car_points_labeled_car(one), scene.num_car * 8 / 10);
    EXPECT_EQ(one.counts.instances, 1U);
    // With every cluster kept (the default), DBSCAN only drops noise: the rim's cluster stays
    // unless the size filter sheds it (the car's angular extent at the wall's depth, 10 m
    // further, is a car far larger than any car) or the depth-gap filter does (10 m behind the
    // car's face, deeper than any car's 6.4 m footprint diagonal).
    config.dbscan_keep = ClusterKeep::kAll;
    config.size_filter = false;
    config.depth_gap_filter = false;
    const LiftResult all = lift_points(scene.points, cameras, config);
    EXPECT_GT(scene.wall_points_labeled_car(all), 0U);
    EXPECT_EQ(all.counts.size_removed, 0U);
    EXPECT_EQ(all.counts.behind_removed, 0U);
    config.size_filter = true;
    const LiftResult sized = lift_points(scene.points, cameras, config);
    EXPECT_EQ(scene.wall_points_labeled_car(sized), 0U);
    EXPECT_EQ(sized.counts.size_removed, scene.wall_points_labeled_car(all));
    EXPECT_EQ(scene.car_points_labeled_car(sized), scene.car_points_labeled_car(all));
    config.size_filter = false;
    config.depth_gap_filter = true;
    const LiftResult gap = lift_points(scene.points, cameras, config);
    EXPECT_EQ(scene.wall_points_labeled_car(gap), 0U);
    EXPECT_EQ(gap.counts.behind_removed, scene.wall_points_labeled_car(all));
    EXPECT_EQ(scene.car_points_labeled_car(gap), scene.car_points_labeled_car(all));
    // Both on (the defaults): the size filter, which runs first, takes the wall.
    config.size_filter = true;
    const LiftResult both = lift_points(scene.points, cameras, config);
    EXPECT_EQ(both.counts.size_removed, scene.wall_points_labeled_car(all));
    EXPECT_EQ(both.counts.behind_removed, 0U);
}

// A far car (60 m) as a LiDAR sees it: returns 0.2 m apart along a ring, rings 0.35 m apart.
// Within a fixed 0.3 m radius each return has 2 neighbours, fewer than DBSCAN's 5: all noise.
// The radius read from the points' own spacing (2 x their median 4th-neighbour distance, 0.4 m)
// keeps the car whole, as does the sensor-specific range-scaled one (0.015 x 60 m = 0.9 m).
// One 320 x 200 front camera whose whole image is the mask (id 1) of one track of class_id and
// global id global_id.
struct WholeImageMask {
    core::CameraSensor camera = front_camera(320, 200, 200.0);
    std::vector<std::uint16_t> instance = std::vector<std::uint16_t>(320 * 200, 1U);
    std::vector<std::uint8_t> semantic;
    std::vector<core::MaskTrack> tracks;

    WholeImageMask(core::ClassId class_id, std::uint32_t global_id)
        : semantic(320 * 200, static_cast<std::uint8_t>(class_id)) {
        core::MaskTrack track;
        track.id = 1;
        track.class_id = class_id;
        track.global_id = global_id;
        tracks = {track};
    }
    [[nodiscard]] std::vector<LiftCamera> cameras() const {
        return {{&camera, instance, semantic, tracks}};
    }
};

// An object's surfaces are sampled unevenly: the face towards the sensor densely, a surface at a
// grazing angle (a roof, a truck's chassis) with rings 1 / cos a as far apart. A car side at 20 m
// sampled every 0.2 m (the instance's median k-distance) and a roof patch behind it sampled every
// 0.5 m (a surface at 66 degrees): with twice the median as radius (0.4 m) the roof is noise;
// with three times it (0.6 m, the default) the roof is kept but for its four corners, whose
// nearest core point is a diagonal (0.71 m) away.
TEST(Lift, DbscanRadiusCoversAnObjectsSparserSurfaces) {
    std::vector<core::PointXYZI> points;
    for (int row = 0; row < 9; ++row)  // 3.8 x 1.6 m: the interior's 0.2 m is the median
        for (int col = 0; col < 20; ++col)
            points.push_back({20.0F, -1.9F + 0.2F * static_cast<float>(col),
                              0.3F + 0.2F * static_cast<float>(row), 0.3F});
    constexpr std::size_t kRoof = 16;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            points.push_back({21.0F + 0.5F * static_cast<float>(i),
                              -0.75F + 0.5F * static_cast<float>(j), 1.5F, 0.3F});
    const WholeImageMask car(core::ClassId::kCar, 3);
    const std::vector<LiftCamera> cameras = car.cameras();
    LiftConfig config;
    config.parallax_filter = false;
    config.ground_filter = false;
    config.dbscan_eps_spacing = 2.0;
    const LiftResult twice = lift_points(points, cameras, config);
    EXPECT_EQ(twice.counts.dbscan_removed, kRoof);
    config.dbscan_eps_spacing = LiftConfig{}.dbscan_eps_spacing;
    ASSERT_DOUBLE_EQ(config.dbscan_eps_spacing, 3.0);
    const LiftResult thrice = lift_points(points, cameras, config);
    EXPECT_EQ(thrice.counts.dbscan_removed, 4U);
    EXPECT_EQ(thrice.counts.thing_points, points.size() - 4);
}

TEST(Lift, DbscanRadiusGrowsWithRangeSoFarCarsSurvive) {
    std::vector<core::PointXYZI> points;
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 10; ++col)
            points.push_back({60.0F, -0.9F + 0.2F * static_cast<float>(col),
                              0.3F + 0.35F * static_cast<float>(row), 0.3F});
    const WholeImageMask car(core::ClassId::kCar, 3);
    const std::vector<LiftCamera> cameras = car.cameras();
    LiftConfig config;
    config.parallax_filter = false;
    ASSERT_DOUBLE_EQ(config.dbscan_eps_spacing, 3.0);
    const LiftResult spaced = lift_points(points, cameras, config);
    EXPECT_EQ(spaced.counts.thing_points, points.size());
    EXPECT_EQ(spaced.counts.dbscan_removed, 0U);
    config.dbscan_eps_spacing = 0.0;
    config.dbscan_eps_per_m = 0.015;
    const LiftResult scaled = lift_points(points, cameras, config);
    EXPECT_EQ(scaled.counts.thing_points, points.size());
    config.dbscan_eps_per_m = 0.0;  // the paper's fixed radius
    const LiftResult fixed = lift_points(points, cameras, config);
    EXPECT_EQ(fixed.counts.thing_points, 0U);
    EXPECT_EQ(fixed.counts.dbscan_removed, points.size());
}

// A car at 40 m gives 4 returns; its mask also holds 2 returns of something 12 m behind it. Every
// point's 4th neighbour lies across the gap, so the radius (3 x the median k-distance) spans it
// and DBSCAN makes one cluster of all 6: the depth-gap filter has no second cluster to judge.
// Split at the car's footprint diagonal (6.4 m) the 2 far returns are a piece of their own, more
// than that behind the car's 4, and lose the label (session 8: keyframe car 17, pedestrian 40).
TEST(Lift, SparseInstanceIsSplitAtItsClassDiagonal) {
    const std::vector<core::PointXYZI> points = {
        {40.0F, -0.8F, 0.6F, 0.3F}, {40.1F, -0.3F, 0.9F, 0.3F}, {40.0F, 0.2F, 0.7F, 0.3F},
        {40.1F, 0.7F, 1.0F, 0.3F},  {52.0F, 0.0F, 1.2F, 0.3F},  {52.1F, 0.5F, 1.3F, 0.3F}};
    const WholeImageMask car(core::ClassId::kCar, 3);
    const std::vector<LiftCamera> cameras = car.cameras();
    LiftConfig config;
    config.parallax_filter = false;
    config.ground_filter = false;
    config.split_wide_clusters = true;
    const LiftResult split = lift_points(points, cameras, config);
    EXPECT_EQ(split.counts.thing_points, 4U);
    EXPECT_EQ(split.counts.behind_removed, 2U);
    for (std::size_t i = 0; i < points.size(); ++i)
        EXPECT_EQ(split.labels[i].instance_id, i < 4 ? 3U : 0U) << i;
    config.split_wide_clusters = false;  // the default: one cluster, all 6 keep the car's id
    const LiftResult whole = lift_points(points, cameras, config);
    EXPECT_EQ(whole.counts.thing_points, points.size());
    // Too few for a DBSCAN core (2 + 2 returns): kept as one cluster (dbscan_keep_small), which
    // the split and the depth-gap filter judge like any other.
    const std::vector<core::PointXYZI> sparse = {points[0], points[1], points[4], points[5]};
    config.dbscan_keep_small = true;
    config.split_wide_clusters = true;
    const LiftResult small = lift_points(sparse, cameras, config);
    EXPECT_EQ(small.counts.thing_points, 2U);
    EXPECT_EQ(small.labels[0].instance_id, 3U);
    EXPECT_EQ(small.labels[3].instance_id, 0U);
}

// A far cyclist gives 4 returns, fewer than a DBSCAN core needs: DBSCAN calls all of them noise
// (the default); with dbscan_keep_small instances that small are kept whole.
TEST(Lift, InstancesTooSmallForDbscanAreRemovedUnlessKeptWhole) {
    const std::vector<core::PointXYZI> points = {{45.0F, 0.0F, 0.5F, 0.3F},
                                                 {45.0F, 0.1F, 1.0F, 0.3F},
                                                 {45.1F, 0.0F, 1.5F, 0.3F},
                                                 {45.0F, -0.1F, 1.2F, 0.3F}};
    const WholeImageMask cyclist(core::ClassId::kBicyclist, 5);
    const std::vector<LiftCamera> cameras = cyclist.cameras();
    LiftConfig config;
    ASSERT_GT(config.dbscan.min_points, points.size());
    const LiftResult removed = lift_points(points, cameras, config);  // DBSCAN's own definition
    EXPECT_EQ(removed.counts.thing_points, 0U);
    EXPECT_EQ(removed.counts.dbscan_removed, points.size());
    config.dbscan_keep_small = true;
    const LiftResult kept = lift_points(points, cameras, config);
    EXPECT_EQ(kept.counts.thing_points, points.size());
    for (const core::PointLabel& l : kept.labels)
        EXPECT_EQ(l.instance_id, 5U);
}

TEST(Lift, NonFinitePointsAreSkippedAndCounted) {
    WallScene scene;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    scene.points[0].x = nan;
    scene.points[1].z = inf;
    scene.points[2].intensity = -inf;
    const std::vector<LiftCamera> cameras = {scene.lift_camera()};
    const LiftResult r = lift_points(scene.points, cameras, LiftConfig{});
    EXPECT_EQ(r.counts.non_finite, 3U);
    ASSERT_EQ(r.labels.size(), scene.points.size());
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(r.labels[i].class_id, 0U);
        EXPECT_EQ(r.labels[i].instance_id, 0U);
    }
    EXPECT_EQ(r.counts.in_view, scene.points.size() - 3);
}

TEST(Lift, PointsOutsideEveryCameraStayUnlabeled) {
    const WallScene scene;
    std::vector<core::PointXYZI> points = {{-10.0F, 0.0F, 1.0F, 0.1F},  // behind
                                           {5.0F, 40.0F, 1.0F, 0.1F},   // far outside the FOV
                                           {15.0F, 0.0F, 3.5F, 0.1F}};  // on the wall, in view
    const std::vector<LiftCamera> cameras = {scene.lift_camera()};
    const LiftResult r = lift_points(points, cameras, LiftConfig{});
    EXPECT_EQ(r.labels[0].class_id, 0U);
    EXPECT_EQ(r.labels[1].class_id, 0U);
    EXPECT_EQ(r.labels[2].class_id, static_cast<std::uint16_t>(core::ClassId::kBuilding));
    EXPECT_EQ(r.counts.in_view, 1U);
}

TEST(Lift, MasksOfTheWrongSizeAreRefused) {
    const WallScene scene;
    LiftCamera camera = scene.lift_camera();
    const std::vector<std::uint16_t> small(100, 0U);
    camera.instance = small;
    const std::vector<LiftCamera> cameras = {camera};
    EXPECT_THROW((void)lift_points(scene.points, cameras, LiftConfig{}), std::invalid_argument);
}

TEST(Projection, MatchesThePinholeModelAndRejectsBehindAndOutside) {
    core::CameraSensor camera = front_camera(320, 200, 250.0);
    camera.model = core::PinholeCamera(
        320, 200, {250.0, 250.0, 159.5, 99.5},
        {core::DistortionModel::kRadialTangential, -0.05, 0.01, 0.001, -0.001, 0.0});
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> coord(-30.0F, 30.0F);
    std::vector<core::PointXYZI> points(20000);
    for (core::PointXYZI& p : points)
        p = {coord(rng), coord(rng), coord(rng) / 5.0F, 0.0F};
    std::vector<ProjectedPoint> projected;
    const CameraProjector projector(camera);
    projector.project(points, {}, 0, points.size(), projected);
    const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
    std::size_t expected = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3d pc =
            T_camera_vehicle * Eigen::Vector3d(points[i].x, points[i].y, points[i].z);
        const auto pixel = camera.model.project(pc);
        if (!pixel || !camera.model.in_image(*pixel)) continue;
        ++expected;
        ASSERT_LT(k, projected.size());
        ASSERT_EQ(projected[k].point, i);
        EXPECT_NEAR(projected[k].u_px, pixel->x(), 1e-3);
        EXPECT_NEAR(projected[k].v_px, pixel->y(), 1e-3);
        EXPECT_NEAR(projected[k].depth_m, pc.z(), 1e-4);
        // The nearest pixel, row-major: the rounded position, clamped into the image.
        const int u = std::min(319, static_cast<int>(std::floor(pixel->x() + 0.5)));
        const int v = std::min(199, static_cast<int>(std::floor(pixel->y() + 0.5)));
        EXPECT_EQ(projected[k].pixel, static_cast<std::uint32_t>(v * 320 + u));
        ++k;
    }
    EXPECT_EQ(projected.size(), expected);
    EXPECT_GT(expected, 1000U);
}

// The reference: O(n^2) neighbourhoods, clusters by breadth-first search over core points in
// index order, border points to the lowest label among their core neighbours.
DbscanResult brute_force_dbscan(const std::vector<Eigen::Vector3f>& points,
                                const DbscanConfig& config) {
    const std::size_t n = points.size();
    std::vector<std::vector<std::size_t>> neighbours(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
            if ((points[i] - points[j]).squaredNorm() <=
                static_cast<float>(config.eps_m * config.eps_m))
                neighbours[i].push_back(j);
    std::vector<bool> core(n);
    for (std::size_t i = 0; i < n; ++i)
        core[i] = neighbours[i].size() >= config.min_points;
    DbscanResult r;
    r.labels.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        if (!core[i] || r.labels[i] >= 0) continue;
        const std::int32_t label = r.num_clusters++;
        std::vector<std::size_t> queue = {i};
        r.labels[i] = label;
        while (!queue.empty()) {
            const std::size_t p = queue.back();
            queue.pop_back();
            for (const std::size_t q : neighbours[p]) {
                if (core[q] && r.labels[q] < 0) {
                    r.labels[q] = label;
                    queue.push_back(q);
                }
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (core[i]) continue;
        for (const std::size_t q : neighbours[i])
            if (core[q] && (r.labels[i] < 0 || r.labels[q] < r.labels[i]))
                r.labels[i] = r.labels[q];
    }
    return r;
}

std::vector<Eigen::Vector3f> random_cloud(unsigned seed, std::size_t n, float extent_m) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> uniform(0.0F, extent_m);
    std::normal_distribution<float> blob(0.0F, 0.4F);
    std::vector<Eigen::Vector3f> points;
    std::vector<Eigen::Vector3f> centres;
    for (int c = 0; c < 6; ++c)
        centres.emplace_back(uniform(rng), uniform(rng), uniform(rng) / 4.0F);
    for (std::size_t i = 0; i < n; ++i) {
        if (i % 4 == 0) {
            points.emplace_back(uniform(rng), uniform(rng), uniform(rng) / 4.0F);  // noise
        } else {
            const Eigen::Vector3f& c = centres[i % centres.size()];
            points.emplace_back(c.x() + blob(rng), c.y() + blob(rng), c.z() + blob(rng));
        }
    }
    return points;
}

TEST(Dbscan, AgreesWithBruteForceOnRandomClouds) {
    DbscanWorkspace workspace;  // reused across calls, as the lift does
    for (unsigned seed = 1; seed <= 12; ++seed) {
        const std::size_t n = 200 + 150 * seed;
        const float extent = 4.0F + static_cast<float>(seed);
        std::vector<Eigen::Vector3f> points = random_cloud(seed, n, extent);
        if (seed % 3 == 0) points.emplace_back(2000.0F, -500.0F, 40.0F);  // sparse-grid path
        for (const DbscanConfig config : {DbscanConfig{0.3, 5}, DbscanConfig{0.5, 3},
                                          DbscanConfig{0.8, 10}, DbscanConfig{0.2, 1}}) {
            const DbscanResult expected = brute_force_dbscan(points, config);
            DbscanResult got;
            dbscan(points, config, got, workspace);
            ASSERT_EQ(got.num_clusters, expected.num_clusters)
                << "seed " << seed << " eps " << config.eps_m;
            ASSERT_EQ(got.labels, expected.labels) << "seed " << seed << " eps " << config.eps_m;
        }
    }
}

TEST(Dbscan, LargeCloudIsIndependentOfThreadCount) {
    const std::vector<Eigen::Vector3f> points = random_cloud(99, 30000, 30.0F);
    DbscanResult one;
    DbscanResult two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = dbscan(points, DbscanConfig{});
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = dbscan(points, DbscanConfig{});
    }
    EXPECT_EQ(one.labels, two.labels);
    EXPECT_GT(one.num_clusters, 5);
}

TEST(Dbscan, EdgeCases) {
    EXPECT_EQ(dbscan({}, DbscanConfig{}).num_clusters, 0);
    const std::vector<Eigen::Vector3f> one = {{1.0F, 2.0F, 3.0F}};
    EXPECT_EQ(dbscan(one, DbscanConfig{0.3, 1}).labels, (std::vector<std::int32_t>{0}));
    EXPECT_EQ(dbscan(one, DbscanConfig{0.3, 2}).labels, (std::vector<std::int32_t>{-1}));
    EXPECT_THROW((void)dbscan(one, DbscanConfig{0.0, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace zopp::lift
