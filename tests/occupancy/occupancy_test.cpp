// SPDX-License-Identifier: MIT
// The occupancy reconstruction on analytic scenes (a road, a wall at a known offset inside a
// voxel, a car driving past), numpy reading the npz back, the stage's errors, and the synthetic
// world scored by the evaluator.
#include "zopp/occupancy/occupancy.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <optional>
#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/pipeline/stages/occupancy_stage.hpp"

namespace zopp::occupancy {
namespace {

using core::ClassId;

// An analytic street: the road plane z = 0, optionally a wall x = wall_x_m (building), and a car
// box; the LiDAR at (0, 0, 2) casts a regular fan of rays.
struct AnalyticScene {
    std::optional<double> wall_x_m;
    std::optional<core::Box3> car;
    std::uint32_t car_id = 7;
};

constexpr double kLidarHeightM = 2.0;

// Ray-box slab test in the box frame; the entry distance, if hit.
std::optional<double> hit_box(const core::Box3& box,
                              const Eigen::Vector3d& o,
                              const Eigen::Vector3d& d) {
    const core::SE3 T_box = box.pose().inverse();
    const Eigen::Vector3d ob = T_box * o;
    const Eigen::Vector3d db = T_box.rotation() * d;
    double t0 = 0.0;
    double t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
        const double half = 0.5 * box.size[a];
        if (std::abs(db[a]) < 1e-12) {
            if (std::abs(ob[a]) > half) return std::nullopt;
            continue;
        }
        double lo = (-half - ob[a]) / db[a];
        double hi = (half - ob[a]) / db[a];
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(t0, lo);
        t1 = std::min(t1, hi);
        if (t0 > t1) return std::nullopt;
    }
    return t0;
}

void sweep(const AnalyticScene& scene,
           core::PointCloud& cloud,
           std::vector<core::PointLabel>& labels) {
    const Eigen::Vector3d o(0.0, 0.0, kLidarHeightM);
    for (int e = 0; e < 90; ++e) {
        const double elevation = (-35.0 + 0.5 * e) * std::numbers::pi / 180.0;
        for (int a = 0; a < 900; ++a) {
            const double azimuth = a * 0.4 * std::numbers::pi / 180.0;
            const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
            double best = 60.0;
            core::PointLabel label;
            if (d.z() < 0.0 && -o.z() / d.z() < best) {
                best = -o.z() / d.z();
                label = {static_cast<std::uint16_t>(ClassId::kRoad), 0, 0};
            }
            if (scene.wall_x_m && d.x() > 0.0 && (*scene.wall_x_m - o.x()) / d.x() < best) {
                best = (*scene.wall_x_m - o.x()) / d.x();
                label = {static_cast<std::uint16_t>(ClassId::kBuilding), 0, 0};
            }
            if (scene.car) {
                const auto t = hit_box(*scene.car, o, d);
                if (t && *t < best) {
                    best = *t;
                    label = {static_cast<std::uint16_t>(ClassId::kCar), 0, scene.car_id};
                }
            }
            if (best >= 60.0) continue;
            const Eigen::Vector3d p = o + best * d;
            cloud.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                    static_cast<float>(p.z()), 0.5F});
            labels.push_back(label);
        }
    }
}

core::SequenceInfo analytic_info(std::size_t frames, bool camera) {
    core::SequenceInfo info;
    info.name = "analytic";
    info.frame_count = frames;
    info.lidars.push_back(
        {"TOP", core::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, kLidarHeightM))});
    if (camera) {
        // Looking along +x from 1.5 m (camera axes: x right = -y, y down = -z, z forward = +x).
        Eigen::Matrix3d R;
        R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
        info.cameras.push_back({"FRONT", core::PinholeCamera(64, 48, {50.0, 50.0, 31.5, 23.5}),
                                core::SE3(R, Eigen::Vector3d(0.0, 0.0, 1.5))});
    }
    return info;
}

std::vector<core::FramePose> static_poses(std::size_t frames) {
    std::vector<core::FramePose> poses(frames);
    for (std::size_t f = 0; f < frames; ++f)
        poses[f] = {f, 0.1 * static_cast<double>(f), core::SE3()};
    return poses;
}

// Reconstructs frames of scenes_by_frame and decodes frame `decode_frame`.
core::OccupancyGrid reconstruct(const std::vector<AnalyticScene>& scenes,
                                const std::vector<core::Track>& tracks,
                                std::size_t decode_frame,
                                bool camera = false,
                                OccupancyConfig config = {}) {
    const core::SequenceInfo info = analytic_info(scenes.size(), camera);
    SceneReconstruction scene(config, info, static_poses(scenes.size()), tracks);
    std::vector<std::vector<core::PointCloud>> clouds(scenes.size());
    for (std::size_t f = 0; f < scenes.size(); ++f) {
        clouds[f].resize(1);
        std::vector<core::PointLabel> labels;
        sweep(scenes[f], clouds[f][0], labels);
        scene.integrate(f, clouds[f], labels);
    }
    scene.finalize();
    return scene.decode(decode_frame, clouds[decode_frame]);
}

// Voxel (ix, iy, iz) of the default grid holding a vehicle-frame point.
std::size_t voxel_at(const core::OccupancyGrid& grid, double x, double y, double z) {
    const auto v = grid.spec.voxel_of(Eigen::Vector3d(x, y, z));
    EXPECT_TRUE(v.has_value());
    return grid.index((*v)[0], (*v)[1], (*v)[2]);
}

TEST(Occupancy, RoadIsOneLayerWithGroundBelowAndFreeAbove) {
    const core::OccupancyGrid grid = reconstruct({AnalyticScene{}, AnalyticScene{}}, {}, 1);
    const auto road = static_cast<std::uint8_t>(ClassId::kRoad);
    // The road at z = 0 lies in the layer [-0.2, 0.2]; everything below is ground too; above is
    // free. Checked on a ring of columns 4 to 12 m out.
    for (double r = 4.1; r < 12.0; r += 1.3) {
        EXPECT_EQ(grid.semantics[voxel_at(grid, r, 0.1, 0.0)], road) << r;
        EXPECT_EQ(grid.semantics[voxel_at(grid, r, 0.1, -0.5)], road) << r;
        EXPECT_EQ(grid.semantics[voxel_at(grid, r, 0.1, -0.9)], road) << r;
        EXPECT_EQ(grid.semantics[voxel_at(grid, r, 0.1, 0.3)], core::kOccFree) << r;
        EXPECT_EQ(grid.semantics[voxel_at(grid, -r, -r, 1.5)], core::kOccFree) << r;
        // LiDAR visibility: the return's voxel and the air above it, not the ground below.
        EXPECT_EQ(grid.mask_lidar[voxel_at(grid, r, 0.1, 0.0)], 1) << r;
        EXPECT_EQ(grid.mask_lidar[voxel_at(grid, r, 0.1, -0.5)], 0) << r;
    }
    EXPECT_EQ(grid.mask_lidar[voxel_at(grid, 0.1, 0.1, kLidarHeightM)], 1);
    // Nothing moves.
    for (float f : grid.flow)
        ASSERT_EQ(f, 0.0F);
}

// The centre test: a wall inside a voxel occupies that voxel when the voxel's centre lies
// behind the wall, else the voxel behind it (Occ3D and the synthetic truth: a voxel is occupied
// when its centre is inside the solid). Voxel boundaries along x are at 10.0 and 10.4.
TEST(Occupancy, WallOccupiesTheVoxelWhoseCentreIsBehindIt) {
    const auto building = static_cast<std::uint8_t>(ClassId::kBuilding);
    for (const double wall_x : {10.1, 10.3}) {
        AnalyticScene scene;
        scene.wall_x_m = wall_x;
        const core::OccupancyGrid grid = reconstruct({scene, scene, scene}, {}, 2, true);
        for (const double z : {0.9, 1.3, 1.7}) {
            const std::size_t before = voxel_at(grid, 9.8, 0.1, z);
            const std::size_t at = voxel_at(grid, 10.2, 0.1, z);
            const std::size_t behind = voxel_at(grid, 10.6, 0.1, z);
            EXPECT_EQ(grid.semantics[before], core::kOccFree) << wall_x << " " << z;
            if (wall_x < 10.2) {
                EXPECT_EQ(grid.semantics[at], building) << wall_x << " " << z;
            } else {
                EXPECT_EQ(grid.semantics[at], core::kOccFree) << wall_x << " " << z;
                EXPECT_EQ(grid.semantics[behind], building) << wall_x << " " << z;
            }
        }
        // The camera sees up to the wall, not behind it.
        EXPECT_EQ(grid.mask_camera[voxel_at(grid, 6.2, 0.1, 1.5)], 1);
        EXPECT_EQ(grid.mask_camera[voxel_at(grid, 12.2, 0.1, 1.5)], 0);
        EXPECT_EQ(grid.mask_camera[voxel_at(grid, -6.2, 0.1, 1.5)], 0);  // behind the camera
    }
}

// A car drives along +y at 5 m/s past a static ego: its voxels carry (0, 5) m/s and are where
// its box is in the decoded frame; it leaves no trail in the background.
std::pair<std::vector<AnalyticScene>, std::vector<core::Track>> driving_car(std::size_t frames) {
    std::vector<AnalyticScene> scenes(frames);
    core::Track track;
    track.id = 7;
    track.class_id = ClassId::kCar;
    track.motion = core::MotionState::kDynamic;
    for (std::size_t f = 0; f < frames; ++f) {
        core::Box3 box;
        box.center = {8.0, -4.0 + 0.5 * static_cast<double>(f), 0.75};
        box.size = {4.0, 2.0, 1.5};
        box.heading_rad = std::numbers::pi / 2.0;
        scenes[f].car = box;
        track.boxes.push_back({f, box, 1.0, 100, 0});
    }
    return {scenes, {track}};
}

TEST(Occupancy, MovingCarCarriesItsVelocityAndLeavesNoTrail) {
    const auto [scenes, tracks] = driving_car(9);
    const std::size_t frame = 8;
    const core::OccupancyGrid grid = reconstruct(scenes, tracks, frame);
    const auto car = static_cast<std::uint8_t>(ClassId::kCar);
    const core::PointInBox near_box(tracks[0].boxes[frame].box, 0.45);
    std::size_t car_voxels = 0;
    for (std::size_t ix = 0; ix < grid.dims[0]; ++ix) {
        for (std::size_t iy = 0; iy < grid.dims[1]; ++iy) {
            for (std::size_t iz = 0; iz < grid.dims[2]; ++iz) {
                const std::size_t v = grid.index(ix, iy, iz);
                if (grid.semantics[v] != car) continue;
                ++car_voxels;
                EXPECT_TRUE(near_box(grid.spec.voxel_center(ix, iy, iz))) << ix << " " << iy;
                EXPECT_NEAR(grid.flow[2 * v], 0.0, 1e-4);
                EXPECT_NEAR(grid.flow[2 * v + 1], 5.0, 1e-4);
            }
        }
    }
    EXPECT_GT(car_voxels, 60U);  // the near side, filled to the box inside (4 x 2 x 1.5 m)
    // Where the car was at frame 0 is road again, not car.
    EXPECT_EQ(grid.semantics[voxel_at(grid, 7.1, -4.1, 0.9)], core::kOccFree);
}

TEST(Occupancy, OutputDoesNotDependOnTheThreadCount) {
    const auto [scenes, tracks] = driving_car(6);
    std::optional<core::OccupancyGrid> one;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = reconstruct(scenes, tracks, 3, true);
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    const core::OccupancyGrid two = reconstruct(scenes, tracks, 3, true);
    EXPECT_EQ(one->semantics, two.semantics);
    EXPECT_EQ(one->mask_lidar, two.mask_lidar);
    EXPECT_EQ(one->mask_camera, two.mask_camera);
    EXPECT_EQ(one->flow, two.flow);
}

TEST(Occupancy, BadConfigsAreRefused) {
    OccupancyConfig config;
    config.voxel_m = 0.0;
    EXPECT_THROW(validate(config), std::invalid_argument);
    config = {};
    config.max_z_m = config.min_z_m;
    EXPECT_THROW(validate(config), std::invalid_argument);
    config = {};
    config.voxel_m = 0.02;  // 4000 x 4000 x 320 voxels: tens of GB
    try {
        validate(config);
        FAIL() << "a grid over the memory limit was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("max_memory_mb"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(validate(OccupancyConfig{}));
}

// The independent reader: numpy (Debian's python3-numpy) reads the written grid back.
TEST(OccupancyNpz, NumpyReadsTheDecodedGrid) {
    if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "python3-numpy not installed: the numpy cross-check is skipped";
    AnalyticScene scene;
    scene.wall_x_m = 10.1;
    const auto [cars, tracks] = driving_car(3);
    scene.car = cars[2].car;
    const core::OccupancyGrid grid = reconstruct({cars[0], cars[1], scene}, tracks, 2, true);
    test::TempDir dir;
    io::write_occupancy(dir / "000002.npz", grid);
    std::size_t occupied = 0;
    std::size_t lidar = 0;
    std::size_t camera = 0;
    double flow_y = 0.0;
    for (std::size_t v = 0; v < grid.num_voxels(); ++v) {
        occupied += grid.semantics[v] != 0 ? 1U : 0U;
        lidar += grid.mask_lidar[v];
        camera += grid.mask_camera[v];
        flow_y += grid.flow[2 * v + 1];
    }
    ASSERT_GT(occupied, 0U);
    ASSERT_GT(camera, 0U);
    const std::size_t wall = voxel_at(grid, 10.2, 0.1, 1.3);
    const std::string script =
        "import numpy as np\n"
        "d = np.load('" +
        (dir / "000002.npz").string() +
        "')\n"
        "s, ml, mc, f = d['semantics'], d['mask_lidar'], d['mask_camera'], d['flow']\n"
        "assert s.shape == (200, 200, 16) and s.dtype == np.uint8\n"
        "assert ml.shape == mc.shape == s.shape and ml.dtype == mc.dtype == np.uint8\n"
        "assert f.shape == (200, 200, 16, 2) and f.dtype == np.float32\n"
        "assert int((s != 0).sum()) == " +
        std::to_string(occupied) +
        "\n"
        "assert int(ml.sum()) == " +
        std::to_string(lidar) +
        "\n"
        "assert int(mc.sum()) == " +
        std::to_string(camera) +
        "\n"
        "assert abs(float(f[..., 1].sum(dtype=np.float64)) - " +
        std::to_string(flow_y) +
        ") < 1e-2\n"
        "assert s.reshape(-1)[" +
        std::to_string(wall) +
        "] == 14\n"
        "assert set(np.unique(s)) <= {0, 1, 14, 18, 255}\n";
    std::ofstream(dir / "check.py") << script;
    const int status = std::system(("/usr/bin/python3 " + (dir / "check.py").string()).c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << script;
}

// The stage: a run folder without the boxes stage's or the lift stage's output is refused with
// an error naming the missing stage; so is a grid too large for memory.
TEST(OccupancyStage, NamesTheMissingStage) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 3);
    const io::SequenceReader sequence(dir / "seq");
    const auto stage = pipeline::make_occupancy_stage();
    const nlohmann::json config = stage->default_config();
    std::filesystem::create_directories(dir / "run");
    pipeline::StageContext context{sequence, dir / "run", config, false, {}};
    try {
        stage->run(context);
        FAIL() << "ran without boxes.json";
    } catch (const io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("boxes.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("boxes stage"), std::string::npos) << e.what();
    }
    io::write_boxes(dir / "run" / "boxes.json", {});
    try {
        stage->run(context);
        FAIL() << "ran without points/";
    } catch (const io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("lift stage"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "run" / "occupancy"));
}

TEST(OccupancyStage, RefusesAGridOverTheMemoryLimit) {
    nlohmann::json section = pipeline::occupancy_config_to_json(OccupancyConfig{});
    section["voxel_m"] = 0.02;
    try {
        (void)pipeline::occupancy_config_from_json(section);
        FAIL() << "accepted a grid over the memory limit";
    } catch (const io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("occupancy.max_memory_mb"), std::string::npos)
            << e.what();
    }
    section = pipeline::occupancy_config_to_json(OccupancyConfig{});
    section["min_hits"] = 1.5;
    EXPECT_THROW((void)pipeline::occupancy_config_from_json(section), io::InputError);
    // The defaults round-trip.
    const OccupancyConfig back =
        pipeline::occupancy_config_from_json(pipeline::occupancy_config_to_json({}));
    EXPECT_EQ(back.voxel_m, 0.4);
    EXPECT_EQ(back.max_z_m, 5.4);
}

// The synthetic world with ideal inputs (its own labels and boxes) through the CLI: zopp run
// --from occupancy, scored by zopp eval against the truth.
TEST(OccupancySynth, IdealInputsScoreOnTheTruth) {
    test::TempDir dir;
    const std::string seq = (dir / "seq").string();
    const std::string run = (dir / "run").string();
    ASSERT_EQ(test::run_zopp(dir, "synth --out " + seq + " --frames 6").status, 0);
    std::filesystem::create_directories(dir / "run");
    std::filesystem::copy(dir / "seq" / "gt" / "points", dir / "run" / "points",
                          std::filesystem::copy_options::recursive);
    std::filesystem::copy_file(dir / "seq" / "gt" / "boxes.json", dir / "run" / "boxes.json");
    // The stage itself (zopp run --from occupancy would want the earlier stages' outputs).
    const io::SequenceReader sequence(dir / "seq");
    const auto stage = pipeline::make_occupancy_stage();
    const nlohmann::json config = stage->default_config();
    pipeline::StageContext context{sequence, dir / "run", config, false, {}};
    stage->run(context);
    const auto scored =
        test::run_zopp(dir, "eval --gt " + seq + " --pred " + run + " --tasks occ --json " +
                                (dir / "metrics.json").string());
    ASSERT_EQ(scored.status, 0) << scored.err;
    const nlohmann::json metrics = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
    const double miou = metrics.at("occ").at("miou").get<double>();
    EXPECT_GE(miou, 0.45) << scored.out;
    EXPECT_GE(metrics.at("occ").at("iou").at("road").get<double>(), 0.8) << scored.out;
    EXPECT_LT(metrics.at("occ").at("flow_epe").get<double>(), 3.0) << scored.out;
}

}  // namespace
}  // namespace zopp::occupancy
