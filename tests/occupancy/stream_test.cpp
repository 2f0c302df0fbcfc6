// SPDX-License-Identifier: MIT
// The streamed reconstruction (occupancy/stream.hpp) against the in-memory one on a drive down
// an analytic street (road, two facades, a car overtaking the ego): the same grid in every
// frame, and a live world that stays the same size when the drive is four times longer.
#include "zopp/occupancy/stream.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <gtest/gtest.h>

#include "zopp/core/box.hpp"

namespace zopp::occupancy {
namespace {

using core::ClassId;

constexpr double kEgoStepM = 2.0;  // per frame, along world x
constexpr double kLidarHeightM = 2.0;
constexpr double kFacadeY = 11.0;
constexpr std::uint32_t kCarId = 7;

// The car in world coordinates: one lane to the right, a little faster than the ego.
core::Box3 car_world(std::size_t f) {
    core::Box3 box;
    box.center = {6.0 + 2.3 * static_cast<double>(f), -3.0, 0.8};
    box.size = {4.5, 1.9, 1.6};
    return box;
}

core::SE3 ego_pose(std::size_t f) {
    return core::SE3(Eigen::Matrix3d::Identity(),
                     Eigen::Vector3d(kEgoStepM * static_cast<double>(f), 0.0, 0.0));
}

// The nearest hit along a ray in the world: road z = 0, facades y = +-kFacadeY, the car (its
// axis-aligned box: a slab test).
std::optional<std::pair<double, core::PointLabel>> cast(const Eigen::Vector3d& o,
                                                        const Eigen::Vector3d& d,
                                                        const core::Box3& car) {
    double best = 30.0;
    core::PointLabel label;
    if (d.z() < 0.0 && -o.z() / d.z() < best) {
        best = -o.z() / d.z();
        label = {static_cast<std::uint16_t>(ClassId::kRoad), 0, 0};
    }
    if (std::abs(d.y()) > 1e-9) {
        const double t = ((d.y() > 0.0 ? kFacadeY : -kFacadeY) - o.y()) / d.y();
        if (t > 0.0 && t < best) {
            best = t;
            label = {static_cast<std::uint16_t>(ClassId::kBuilding), 0, 0};
        }
    }
    double t0 = 0.0, t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
        const double lo = car.center[a] - 0.5 * car.size[a];
        const double hi = car.center[a] + 0.5 * car.size[a];
        if (std::abs(d[a]) < 1e-12) {
            if (o[a] < lo || o[a] > hi) t0 = 1e300;
            continue;
        }
        const double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
    }
    if (t0 <= t1 && t0 < best) {
        best = t0;
        label = {static_cast<std::uint16_t>(ClassId::kCar), 0, kCarId};
    }
    if (best >= 30.0) return std::nullopt;
    return std::pair{best, label};
}

// Frame f's sweep in its vehicle frame.
FrameInput sweep(std::size_t f) {
    FrameInput in;
    in.clouds.resize(1);
    const Eigen::Vector3d o = ego_pose(f).translation() + Eigen::Vector3d(0, 0, kLidarHeightM);
    for (int e = 0; e < 24; ++e) {
        const double elevation = (-30.0 + 1.25 * e) * std::numbers::pi / 180.0;
        for (int a = 0; a < 360; ++a) {
            const double azimuth = a * std::numbers::pi / 180.0;
            const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
            const auto hit = cast(o, d, car_world(f));
            if (!hit) continue;
            const Eigen::Vector3d p = o + hit->first * d - ego_pose(f).translation();
            in.clouds[0].points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                           static_cast<float>(p.z()), 0.5F});
            in.labels.push_back(hit->second);
        }
    }
    return in;
}

struct Drive {
    core::SequenceInfo info;
    std::vector<core::FramePose> poses;
    std::vector<core::Track> tracks;
};

Drive drive(std::size_t frames) {
    Drive d;
    d.info.name = "street";
    d.info.frame_count = frames;
    d.info.lidars.push_back(
        {"TOP", core::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, kLidarHeightM))});
    core::Track car{kCarId, ClassId::kCar, core::MotionState::kDynamic, {}};
    for (std::size_t f = 0; f < frames; ++f) {
        d.poses.push_back({f, 0.1 * static_cast<double>(f), ego_pose(f)});
        car.boxes.push_back(
            {f, core::transform_box(ego_pose(f).inverse(), car_world(f)), 1.0, 100, 0});
    }
    d.tracks.push_back(car);
    return d;
}

// A 24 x 24 m grid: quick, and far smaller than the LiDAR's reach (30 m), as on a real car.
OccupancyConfig small_grid() {
    OccupancyConfig config;
    config.min_x_m = config.min_y_m = -12.0;
    config.max_x_m = config.max_y_m = 12.0;
    return config;
}

StreamStats stream(const Drive& d, std::vector<core::OccupancyGrid>* grids) {
    StreamCallbacks io;
    io.read = [](std::size_t f, bool with_labels) {
        FrameInput in = sweep(f);
        if (!with_labels) in.labels.clear();
        return in;
    };
    std::size_t expected = 0;
    io.write = [&](std::size_t f, const core::OccupancyGrid& grid) {
        EXPECT_EQ(f, expected++);  // in frame order
        if (grids != nullptr) grids->push_back(grid);
    };
    return reconstruct_streamed(small_grid(), d.info, d.poses, d.tracks, io);
}

TEST(OccupancyStream, EveryGridEqualsTheInMemoryReconstruction) {
    const Drive d = drive(40);
    std::vector<core::OccupancyGrid> streamed;
    const StreamStats stats = stream(d, &streamed);
    ASSERT_EQ(streamed.size(), 40U);
    SceneReconstruction scene(small_grid(), d.info, d.poses, d.tracks);
    for (std::size_t f = 0; f < 40; ++f) {
        const FrameInput in = sweep(f);
        scene.integrate(f, in.clouds, in.labels);
    }
    scene.finalize();
    std::size_t occupied = 0, moving = 0;
    for (std::size_t f = 0; f < 40; ++f) {
        const core::OccupancyGrid grid = scene.decode(f, sweep(f).clouds);
        EXPECT_EQ(grid.semantics, streamed[f].semantics) << "frame " << f;
        EXPECT_EQ(grid.mask_lidar, streamed[f].mask_lidar) << "frame " << f;
        EXPECT_EQ(grid.mask_camera, streamed[f].mask_camera) << "frame " << f;
        EXPECT_EQ(grid.flow, streamed[f].flow) << "frame " << f;
        for (std::size_t v = 0; v < grid.num_voxels(); ++v) {
            if (grid.semantics[v] != core::kOccFree) ++occupied;
            if (grid.flow[2 * v] != 0.0F) ++moving;
        }
    }
    EXPECT_GT(occupied, 40U * 1000U);  // the road and the facades
    EXPECT_GT(moving, 40U * 10U);      // the car
    const ReconstructionStats& r = scene.stats();
    EXPECT_EQ(stats.reconstruction.static_surfels, r.static_surfels);
    EXPECT_EQ(stats.reconstruction.object_surfels, r.object_surfels);
    EXPECT_EQ(stats.reconstruction.static_points, r.static_points);
    EXPECT_EQ(stats.reconstruction.object_points, r.object_points);
    EXPECT_EQ(stats.reconstruction.dynamic_tracks, 1U);
}

// The regression test for issue 21: the fused world must not grow with the drive. The street
// is the same all along, so a drive four times longer has the same live world (to a margin for
// where the tile borders fall), and holds a small part of what it fused.
TEST(OccupancyStream, LiveWorldDoesNotGrowWithTheDrive) {
    const StreamStats short_drive = stream(drive(50), nullptr);
    const StreamStats long_drive = stream(drive(200), nullptr);
    EXPECT_GT(short_drive.peak_live_cells, 0U);
    EXPECT_LE(long_drive.peak_live_cells, short_drive.peak_live_cells * 11 / 10);
    EXPECT_LE(long_drive.peak_live_surfels, short_drive.peak_live_surfels * 11 / 10);
    EXPECT_LE(long_drive.max_decode_lag, short_drive.max_decode_lag + 1);
    // The decode waits for the LiDAR's reach (30 m) past the grid's tiles: about 40 m, 20 frames.
    EXPECT_LE(long_drive.max_decode_lag, 30U);
    // About 100 m of the 400 m street is live at a time.
    EXPECT_LT(2 * (long_drive.peak_live_cells + long_drive.peak_live_surfels),
              long_drive.reconstruction.static_surfels);
    std::printf(
        "live cells %zu / %zu, surfels %zu / %zu, lag %zu / %zu, fused %zu / %zu\n",
        short_drive.peak_live_cells, long_drive.peak_live_cells, short_drive.peak_live_surfels,
        long_drive.peak_live_surfels, short_drive.max_decode_lag, long_drive.max_decode_lag,
        short_drive.reconstruction.static_surfels, long_drive.reconstruction.static_surfels);
}

}  // namespace
}  // namespace zopp::occupancy
