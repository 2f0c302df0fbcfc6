// SPDX-License-Identifier: MIT
// The generator checked against its own geometry: LiDAR points of an object lie in its box, a
// mask pixel's ray ends on the object of that id, boxes count their points, the occupancy grid
// agrees with the solids, and parallax occlusion really happens.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "zopp/core/box.hpp"
#include "zopp/synth/frame.hpp"
#include "zopp/synth/rng.hpp"
#include "zopp/synth/scene.hpp"
#include "zopp/synth/world.hpp"

namespace {

using zopp::core::ClassId;
namespace synth = zopp::synth;

// Classes a point of a track of class `track` may carry: a cyclist's rider and bicycle.
bool class_fits_track(ClassId point, ClassId track) {
    if (point == track) return true;
    if (track == ClassId::kBicyclist) return point == ClassId::kBicycle;
    if (track == ClassId::kMotorcyclist) return point == ClassId::kMotorcycle;
    return false;
}

class SynthGeometry : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        synth::Scenario scenario;
        scenario.frames = 50;
        world_ = std::make_unique<synth::World>(synth::generate_world(scenario, 7));
        rays_ = std::make_unique<std::vector<std::vector<Eigen::Vector3f>>>(
            synth::camera_ray_tables(*world_));
        for (const std::size_t f : kFrames)
            frames_.push_back(synth::generate_frame(*world_, f, *rays_));
    }
    static void TearDownTestSuite() {
        frames_.clear();
        rays_.reset();
        world_.reset();
    }

    static constexpr std::size_t kFrames[2] = {0, 22};
    static std::unique_ptr<synth::World> world_;
    static std::unique_ptr<std::vector<std::vector<Eigen::Vector3f>>> rays_;
    static std::vector<synth::SynthFrame> frames_;
};

std::unique_ptr<synth::World> SynthGeometry::world_;
std::unique_ptr<std::vector<std::vector<Eigen::Vector3f>>> SynthGeometry::rays_;
std::vector<synth::SynthFrame> SynthGeometry::frames_;

TEST_F(SynthGeometry, WorldHasEveryThingClass) {
    std::set<ClassId> classes;
    for (const synth::Agent& agent : world_->agents) {
        EXPECT_EQ(agent.id, static_cast<std::uint32_t>(&agent - world_->agents.data()) + 1);
        classes.insert(agent.model.class_id);
    }
    for (const ClassId c :
         {ClassId::kCar, ClassId::kTruck, ClassId::kBus, ClassId::kOtherVehicle,
          ClassId::kPedestrian, ClassId::kBicyclist, ClassId::kMotorcyclist, ClassId::kSign,
          ClassId::kTrafficLight, ClassId::kPole, ClassId::kConstructionCone, ClassId::kBicycle}) {
        EXPECT_TRUE(classes.count(c)) << zopp::core::class_name(c);
    }
    EXPECT_GT(world_->agents.size(), 30U);
}

TEST_F(SynthGeometry, MovingObjectsTurnStopAndStart) {
    bool turned = false;
    bool stopped = false;
    bool started = false;
    for (const synth::Agent& agent : world_->agents) {
        if (agent.motion != zopp::core::MotionState::kDynamic) continue;
        ASSERT_EQ(agent.states.size(), world_->frame_count);
        const double yaw0 = agent.states.front().pose.yaw_rad;
        bool was_moving = false;
        for (std::size_t f = 1; f < agent.states.size(); ++f) {
            const synth::AgentState& s = agent.states[f];
            if (std::abs(std::remainder(s.pose.yaw_rad - yaw0, 2.0 * std::numbers::pi)) > 1.0) {
                turned = true;
            }
            const double before = agent.states[f - 1].speed_mps;
            if (before > 0.5) was_moving = true;
            if (was_moving && s.speed_mps == 0.0) stopped = true;
            if (before == 0.0 && s.speed_mps > 0.0) started = true;
        }
    }
    EXPECT_TRUE(turned);
    EXPECT_TRUE(stopped);
    EXPECT_TRUE(started);
}

TEST_F(SynthGeometry, LidarMatchesTheSensorSpec) {
    for (const synth::SynthFrame& frame : frames_) {
        ASSERT_EQ(frame.frame.lidar.size(), 1U);
        const zopp::core::PointCloud& cloud = frame.frame.lidar[0];
        EXPECT_GE(cloud.size(), 100000U);
        EXPECT_EQ(frame.labels.size(), cloud.size());
        const Eigen::Vector3d lidar = world_->sensors.lidars[0].T_vehicle_lidar.translation();
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Eigen::Vector3d p = cloud.xyz(i).cast<double>();
            const double range = (p - lidar).norm();
            ASSERT_LE(range, 75.0 + 0.1);
            const double elevation = std::asin((p - lidar).z() / range) * 180.0 / std::numbers::pi;
            ASSERT_GE(elevation, -17.6 - 0.2);
            ASSERT_LE(elevation, 2.4 + 0.2);
            ASSERT_GE(cloud.points[i].intensity, 0.0F);
            ASSERT_LE(cloud.points[i].intensity, 1.0F);
        }
    }
    // The beam table sequence.json carries (docs/formats.md): 64 beams, ascending, from the
    // scenario's min to max elevation, and every return lies on one of them.
    const std::vector<double>& table = world_->sensors.lidars[0].beam_elevations_deg;
    ASSERT_EQ(table.size(), 64U);
    EXPECT_DOUBLE_EQ(table.front(), -17.6);
    EXPECT_DOUBLE_EQ(table.back(), 2.4);
    EXPECT_TRUE(std::is_sorted(table.begin(), table.end()));
    const Eigen::Vector3d lidar = world_->sensors.lidars[0].T_vehicle_lidar.translation();
    const zopp::core::PointCloud& cloud = frames_.front().frame.lidar[0];
    for (std::size_t i = 0; i < cloud.size(); i += 97) {
        const Eigen::Vector3d d = cloud.xyz(i).cast<double>() - lidar;
        const double e = std::atan2(d.z(), d.head<2>().norm()) * 180.0 / std::numbers::pi;
        const auto near = std::lower_bound(table.begin(), table.end(), e - 0.01);
        ASSERT_TRUE(near != table.end() && std::abs(*near - e) < 0.01) << e << " deg";
    }
    // The LiDAR is mounted above the cameras: the premise of parallax occlusion.
    for (const zopp::core::CameraSensor& camera : world_->sensors.cameras) {
        EXPECT_GT(world_->sensors.lidars[0].T_vehicle_lidar.translation().z(),
                  camera.T_vehicle_camera.translation().z() + 0.3);
    }
}

TEST_F(SynthGeometry, PointsOfAnObjectLieInItsBox) {
    for (const synth::SynthFrame& frame : frames_) {
        std::map<std::uint32_t, const synth::FrameBox*> boxes;
        for (const synth::FrameBox& box : frame.boxes)
            boxes[box.track_id] = &box;
        std::map<std::uint32_t, std::uint32_t> counted;
        const zopp::core::PointCloud& cloud = frame.frame.lidar[0];
        std::size_t thing_points = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const zopp::core::PointLabel& label = frame.labels[i];
            const auto cls = static_cast<ClassId>(label.class_id);
            ASSERT_EQ(label.instance_id != 0, zopp::core::is_thing(cls)) << label.class_id;
            if (label.instance_id == 0) continue;
            ++thing_points;
            ++counted[label.instance_id];
            const auto it = boxes.find(label.instance_id);
            ASSERT_NE(it, boxes.end()) << "point of track " << label.instance_id << " has no box";
            // 3 sigma of range noise (0.06 m) plus float rounding.
            ASSERT_TRUE(
                zopp::core::box_contains(it->second->box, cloud.xyz(i).cast<double>(), 0.08))
                << "track " << label.instance_id << " point " << i;
            const synth::Agent& agent = world_->agents[label.instance_id - 1];
            ASSERT_TRUE(class_fits_track(cls, agent.model.class_id));
        }
        EXPECT_GT(thing_points, 1000U);
        for (const synth::FrameBox& box : frame.boxes) {
            EXPECT_EQ(box.num_points, counted[box.track_id]);
            EXPECT_EQ(box.difficulty, box.num_points <= 5 ? 2 : 1);
        }
    }
}

TEST_F(SynthGeometry, CyclistsAreRiderPlusBicycleUnderOneId) {
    std::size_t riders = 0;
    std::size_t bikes = 0;
    for (const synth::SynthFrame& frame : frames_) {
        for (const zopp::core::PointLabel& label : frame.labels) {
            if (label.instance_id == 0) continue;
            const ClassId track = world_->agents[label.instance_id - 1].model.class_id;
            if (track != ClassId::kBicyclist && track != ClassId::kMotorcyclist) continue;
            const auto cls = static_cast<ClassId>(label.class_id);
            if (cls == ClassId::kBicyclist || cls == ClassId::kMotorcyclist) ++riders;
            if (cls == ClassId::kBicycle || cls == ClassId::kMotorcycle) ++bikes;
        }
    }
    EXPECT_GT(riders, 0U);
    EXPECT_GT(bikes, 0U);
}

TEST_F(SynthGeometry, MaskPixelRaysEndOnTheirObject) {
    for (std::size_t k = 0; k < frames_.size(); ++k) {
        const synth::SynthFrame& frame = frames_[k];
        const zopp::core::SE3& T_world_vehicle = frame.frame.pose.T_world_vehicle;
        std::size_t checked = 0;
        for (std::size_t c = 0; c < world_->sensors.cameras.size(); ++c) {
            const zopp::core::CameraSensor& camera = world_->sensors.cameras[c];
            const synth::CameraView& view = frame.views[c];
            const int w = camera.model.width_px();
            for (std::size_t i = 0; i < view.instance.size(); ++i) {
                const std::uint16_t id = view.instance[i];
                const auto cls = static_cast<ClassId>(view.semantic[i]);
                if (id == 0) {
                    ASSERT_FALSE(zopp::core::is_thing(cls));
                    continue;
                }
                const synth::Agent& agent = world_->agents[id - 1u];
                ASSERT_TRUE(class_fits_track(cls, agent.model.class_id));
                // The pixel's ray, from the calibration alone, ends inside the object's box.
                const Eigen::Vector2d pixel(static_cast<double>(i % static_cast<std::size_t>(w)),
                                            static_cast<double>(i / static_cast<std::size_t>(w)));
                const Eigen::Vector3d ray = camera.model.unproject(pixel, 1.0).normalized();
                const Eigen::Vector3d p_camera = static_cast<double>(view.range_m[i]) * ray;
                const Eigen::Vector3d p_world =
                    T_world_vehicle * (camera.T_vehicle_camera * p_camera);
                const zopp::core::Box3 box = world_->box_world(agent, kFrames[k]);
                ASSERT_TRUE(zopp::core::box_contains(box, p_world, 1e-3))
                    << camera.name << " pixel " << pixel.transpose() << " id " << id;
                // ... and projects back onto the same pixel through the distortion.
                const auto back = camera.model.project(p_camera);
                ASSERT_TRUE(back.has_value());
                ASSERT_LT((*back - pixel).norm(), 1e-3);
                ++checked;
            }
        }
        EXPECT_GT(checked, 1000U);
    }
}

// The naive count: points projecting into another object's mask, farther than its surface.
std::size_t naive_parallax(const synth::World& world, const synth::SynthFrame& frame) {
    std::size_t n = 0;
    const zopp::core::PointCloud& cloud = frame.frame.lidar[0];
    for (std::size_t c = 0; c < world.sensors.cameras.size(); ++c) {
        const zopp::core::CameraSensor& camera = world.sensors.cameras[c];
        const zopp::core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Eigen::Vector3d p = T_camera_vehicle * Eigen::Vector3f(cloud.xyz(i));
            const auto pixel = camera.model.project(p);
            if (!pixel || !camera.model.in_image(*pixel)) continue;
            const std::size_t k = static_cast<std::size_t>(std::lround(pixel->y())) *
                                      static_cast<std::size_t>(camera.model.width_px()) +
                                  static_cast<std::size_t>(std::lround(pixel->x()));
            const std::uint16_t id = frame.views[c].instance[k];
            if (id != 0 && id != frame.labels[i].instance_id &&
                p.norm() > static_cast<double>(frame.views[c].range_m[k]) + 0.5) {
                ++n;
            }
        }
    }
    return n;
}

TEST_F(SynthGeometry, ParallaxOcclusionOccurs) {
    std::size_t total = 0;
    for (const synth::SynthFrame& frame : frames_) {
        total += frame.stats.parallax.points;
        std::size_t per_camera = 0;
        for (const std::size_t n : frame.stats.parallax.per_camera)
            per_camera += n;
        EXPECT_EQ(per_camera, frame.stats.parallax.points);
        // The exact count keeps only points whose camera ray is really blocked.
        EXPECT_LE(frame.stats.parallax.points, naive_parallax(*world_, frame));
    }
    EXPECT_GT(total, 100U);
    // With the LiDAR moved to the FRONT camera's centre, the FRONT camera sees every point the
    // LiDAR sees: parallax occlusion is a matter of mounting, not of the counting.
    synth::Scenario same = world_->scenario;
    same.lidar.height_m = same.cameras.height_m;
    same.lidar.x_m = same.cameras.x_m;
    same.frames = 1;
    const synth::World flat = synth::generate_world(same, world_->seed);
    const synth::SynthFrame frame = synth::generate_frame(flat, 0, *rays_);
    EXPECT_EQ(frame.stats.parallax.per_camera[0], 0U);
    EXPECT_GT(frames_[0].stats.parallax.per_camera[0], 0U);
}

TEST_F(SynthGeometry, OccupancyAgreesWithTheSolids) {
    const synth::SynthFrame& frame = frames_[0];
    const zopp::core::OccupancyGrid& grid = frame.occupancy;
    ASSERT_EQ(grid.dims, (std::array<std::size_t, 3>{200, 200, 16}));
    std::size_t thing = 0;
    std::size_t moving = 0;
    for (std::size_t i = 0; i < grid.num_voxels(); ++i) {
        const auto cls = static_cast<ClassId>(grid.semantics[i]);
        if (zopp::core::is_thing(cls)) ++thing;
        const bool flows = grid.flow[2 * i] != 0.0F || grid.flow[2 * i + 1] != 0.0F;
        if (flows) {
            ++moving;
            ASSERT_TRUE(zopp::core::is_thing(cls));
        }
    }
    EXPECT_GT(thing, 100U);
    EXPECT_GT(moving, 10U);
    // Every LiDAR return's voxel was observed by the LiDAR, and is occupied (the surface it hit).
    std::size_t occupied_hits = 0;
    std::size_t in_grid = 0;
    const zopp::core::PointCloud& cloud = frame.frame.lidar[0];
    for (std::size_t i = 0; i < cloud.size(); i += 37) {
        const auto voxel = grid.spec.voxel_of(cloud.xyz(i).cast<double>());
        if (!voxel) continue;
        const std::size_t index = grid.index((*voxel)[0], (*voxel)[1], (*voxel)[2]);
        ASSERT_EQ(grid.mask_lidar[index], 1);
        ++in_grid;
        if (grid.semantics[index] != zopp::core::kOccFree) ++occupied_hits;
    }
    // Noise and voxel edges put a few returns just outside their surface's voxel.
    EXPECT_GT(static_cast<double>(occupied_hits), 0.8 * static_cast<double>(in_grid));
    std::size_t seen_by_camera = 0;
    for (const std::uint8_t m : grid.mask_camera)
        seen_by_camera += m;
    EXPECT_GT(seen_by_camera, 10000U);
}

TEST(Synth, SameSeedSameWorldOtherSeedOtherWorld) {
    synth::Scenario scenario;
    scenario.frames = 5;
    const synth::World a = synth::generate_world(scenario, 3);
    const synth::World b = synth::generate_world(scenario, 3);
    const synth::World c = synth::generate_world(scenario, 4);
    ASSERT_EQ(a.agents.size(), b.agents.size());
    for (std::size_t i = 0; i < a.agents.size(); ++i) {
        EXPECT_EQ(a.agents[i].states.back().pose.x, b.agents[i].states.back().pose.x);
        EXPECT_EQ(a.agents[i].model.size, b.agents[i].model.size);
    }
    bool differs = a.agents.size() != c.agents.size();
    for (std::size_t i = 0; !differs && i < a.agents.size(); ++i)
        differs = a.agents[i].states.back().pose.x != c.agents[i].states.back().pose.x;
    EXPECT_TRUE(differs);
}

TEST(Synth, FramesDoNotDependOnTheThreadCount) {
    synth::Scenario scenario;
    scenario.frames = 2;
    scenario.lidar.azimuth_steps = 600;
    scenario.cameras.width_px = 96;
    scenario.cameras.height_px = 64;
    const synth::World world = synth::generate_world(scenario, 11);
    const auto rays = synth::camera_ray_tables(world);
    const synth::SynthFrame parallel = synth::generate_frame(world, 1, rays);
    synth::SynthFrame serial;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        serial = synth::generate_frame(world, 1, rays);
    }
    ASSERT_EQ(parallel.frame.lidar[0].size(), serial.frame.lidar[0].size());
    EXPECT_EQ(
        0, std::memcmp(parallel.frame.lidar[0].points.data(), serial.frame.lidar[0].points.data(),
                       serial.frame.lidar[0].size() * sizeof(zopp::core::PointXYZI)));
    for (std::size_t c = 0; c < serial.views.size(); ++c) {
        EXPECT_EQ(parallel.views[c].rgb.pixels, serial.views[c].rgb.pixels);
        EXPECT_EQ(parallel.views[c].instance, serial.views[c].instance);
    }
    EXPECT_EQ(parallel.occupancy.semantics, serial.occupancy.semantics);
    EXPECT_EQ(parallel.occupancy.mask_camera, serial.occupancy.mask_camera);
}

TEST(SynthRng, KnownValuesAndRanges) {
    // Pinned values: a change to the generator changes every world, and must be deliberate.
    synth::Rng rng(42);
    EXPECT_EQ(rng.next(), 13696896915399030466ULL);
    EXPECT_EQ(synth::hash_key(1, 2, 3), 1321962074176129191ULL);
    EXPECT_EQ(synth::Rng(7).uniform(), 0.38152029564861734);
    double lo = 1.0;
    double hi = 0.0;
    double sum = 0.0;
    double sum2 = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const double u = rng.uniform();
        lo = std::min(lo, u);
        hi = std::max(hi, u);
        const double n = rng.normal(0.0, 1.0);
        sum += n;
        sum2 += n * n;
    }
    EXPECT_GE(lo, 0.0);
    EXPECT_LT(hi, 1.0);
    EXPECT_NEAR(sum / 20000.0, 0.0, 0.05);
    EXPECT_NEAR(sum2 / 20000.0, 1.0, 0.05);
    EXPECT_EQ(synth::hash_key(1, 2, 3), synth::hash_key(1, 2, 3));
    EXPECT_NE(synth::hash_key(1, 2, 3), synth::hash_key(1, 3, 2));
}

}  // namespace
