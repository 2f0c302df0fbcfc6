// SPDX-License-Identifier: MIT
// Accuracy gates of the boxes stage (docs/boxes.md, "Accuracy in CI"): the box accuracy table
// on known answers, and the boxes stage alone on the truth point labels of the real samples in
// ../shared/data (skipped where absent), with floors set below the measured figures by the
// margins docs/boxes.md gives.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/eval/box_accuracy.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"

namespace zopp {
namespace {

core::Track track_of(std::uint32_t id, core::ClassId c, const core::Box3& b, std::uint32_t pts) {
    core::Track t;
    t.id = id;
    t.class_id = c;
    core::TrackBox tb;
    tb.box = b;
    tb.num_points = pts;
    t.boxes.push_back(tb);
    return t;
}

TEST(BoxAccuracy, KnownAnswers) {
    core::Box3 a;
    a.center = {10.0, 0.0, 0.85};
    a.size = {4.5, 1.9, 1.7};
    core::Box3 b = a;
    b.center = {30.0, 5.0, 0.85};
    const std::vector<core::Track> truth{track_of(1, core::ClassId::kCar, a, 300),
                                         track_of(2, core::ClassId::kCar, b, 30)};
    // The near car exact; the far one 0.4 m too low a top (height 1.3, same bottom), and its
    // axis 90 degrees off.
    core::Box3 low = b;
    low.size.z() = 1.3;
    low.center.z() = 0.65;
    low.heading_rad = 0.5 * 3.141592653589793;
    const std::vector<core::Track> pred{track_of(1, core::ClassId::kCar, a, 300),
                                        track_of(2, core::ClassId::kCar, low, 30)};
    const eval::GroupAccuracy acc = eval::box_accuracy(truth, pred, "vehicle");
    EXPECT_EQ(acc[eval::kAllBuckets].num_gt, 2U);
    EXPECT_NEAR(acc[2].ap3d_07, 1.0, 1e-9);  // >200 points: the exact one
    EXPECT_NEAR(acc[2].median.height_m, 0.0, 1e-9);
    EXPECT_NEAR(acc[0].ap3d_05, 0.0, 1e-9);  // <50 points: the wrong one
    EXPECT_NEAR(acc[0].median.height_m, -0.4, 1e-9);
    EXPECT_NEAR(acc[0].median.top_m, -0.4, 1e-9);
    EXPECT_NEAR(acc[0].median.bottom_m, 0.0, 1e-9);
    EXPECT_NEAR(std::abs(acc[0].median.yaw_deg), 90.0, 1e-6);
    EXPECT_NEAR(acc[0].yaw_over_30, 1.0, 1e-9);
    EXPECT_NEAR(acc[eval::kAllBuckets].recall_1m, 1.0, 1e-9);
    EXPECT_TRUE(acc[1].num_gt == 0);
}

// Floors (fractions) and ceilings; ap3d_07 < 0: not gated.
struct Floors {
    double ap3d_07, ap3d_05, ped_ap3d_05, max_abs_height_m, max_yaw_over_30;
};

// The boxes stage alone on a real sample's truth labels (boxes.labels=truth).
void check_real(const std::string& dataset, const std::filesystem::path& sample, const Floors& f) {
    if (!std::filesystem::exists(sample))
        GTEST_SKIP() << "the sample is absent (" << sample.string()
                     << "): see ../shared/data/SOURCES.md";
    const test::TempDir dir;
    const auto c = test::run_zopp(dir, "convert --from " + dataset + " " + sample.string() +
                                           " --out " + (dir / "seq").string());
    ASSERT_EQ(c.status, 0) << c.err;
    const auto r =
        test::run_zopp(dir, "run " + (dir / "seq").string() + " --out " + (dir / "run").string() +
                                " --from boxes --until boxes --set boxes.labels=truth");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto truth = io::read_boxes(dir / "seq" / "gt" / "boxes.json");
    const auto pred = io::read_boxes(dir / "run" / "boxes.json");
    const eval::BucketAccuracy v = eval::box_accuracy(truth, pred, "vehicle")[eval::kAllBuckets];
    const eval::BucketAccuracy p = eval::box_accuracy(truth, pred, "pedestrian")[eval::kAllBuckets];
    std::printf(
        "[ measure  ] %s: vehicle AP3D@0.7 %.1f @0.5 %.1f height %+.2f m yaw>30 %.1f%%, "
        "pedestrian AP3D@0.5 %.1f\n",
        dataset.c_str(), 100 * v.ap3d_07, 100 * v.ap3d_05, v.median.height_m, 100 * v.yaw_over_30,
        100 * p.ap3d_05);
    if (f.ap3d_07 >= 0.0) {
        EXPECT_GE(v.ap3d_07, f.ap3d_07);
    }
    EXPECT_GE(v.ap3d_05, f.ap3d_05);
    EXPECT_GE(p.ap3d_05, f.ped_ap3d_05);
    EXPECT_LE(std::abs(v.median.height_m), f.max_abs_height_m);
    EXPECT_LE(v.yaw_over_30, f.max_yaw_over_30);
}

const std::filesystem::path kData = ZOPP_SHARED_DATA;

// A short synthetic drive (10 frames, a 32-beam LiDAR, small images): end to end with ideal 2D
// masks, and the boxes stage alone on its truth labels (the synthetic points lie in their
// boxes: the geometric check of the stage). Floors: docs/boxes.md, "Accuracy in CI".
class SynthDrive : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir();
        const std::filesystem::path scenario = *dir_ / "drive.yaml";
        io::write_text_atomic(scenario,
                              "name: short-drive\n"
                              "lidar: {beams: 32, azimuth_steps: 900}\n"
                              "cameras: {width_px: 256, height_px: 160}\n"
                              "occupancy: {voxel_m: 0.8}\n");
        const auto r =
            test::run_zopp(*dir_, "synth --out " + (*dir_ / "seq").string() +
                                      " --frames 10 --seed 3 --scenario " + scenario.string());
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static eval::BucketAccuracy run(const std::string& name,
                                    const std::string& args,
                                    const std::string& group) {
        const auto r = test::run_zopp(*dir_, "run " + (*dir_ / "seq").string() + " --out " +
                                                 (*dir_ / name).string() + " " + args);
        EXPECT_EQ(r.status, 0) << r.err;
        return eval::box_accuracy(io::read_boxes(*dir_ / "seq" / "gt" / "boxes.json"),
                                  io::read_boxes(*dir_ / name / "boxes.json"),
                                  group)[eval::kAllBuckets];
    }
    static test::TempDir* dir_;
};
test::TempDir* SynthDrive::dir_ = nullptr;

TEST_F(SynthDrive, BoxesStageOnTruthLabels) {
    const eval::BucketAccuracy v =
        run("truth", "--from boxes --until boxes --set boxes.labels=truth", "vehicle");
    std::printf(
        "[ measure  ] truth labels: vehicle AP3D@0.7 %.1f recall@1m %.1f height %+.2f m "
        "yaw>30 %.1f%%\n",
        100 * v.ap3d_07, 100 * v.recall_1m, v.median.height_m, 100 * v.yaw_over_30);
    EXPECT_GE(v.ap3d_07, 0.50);
    EXPECT_GE(v.recall_1m, 0.85);
    EXPECT_LE(std::abs(v.median.height_m), 0.1);
    EXPECT_LE(v.yaw_over_30, 0.066);
}

TEST_F(SynthDrive, EndToEndWithIdealMasks) {
    const eval::BucketAccuracy v =
        run("ideal", "--until boxes --set vision.profile=ideal", "vehicle");
    std::printf("[ measure  ] ideal masks: vehicle AP3D@0.5 %.1f recall@2m %.1f\n", 100 * v.ap3d_05,
                100 * v.recall_2m);
    EXPECT_GE(v.ap3d_05, 0.35);
    EXPECT_GE(v.recall_2m, 0.37);
}

TEST(BoxesReal, NuScenesSeq11TruthLabels) {
    check_real("nuscenes", kData / "nuscenes" / "seq11_lidarseg_boxes_surroundocc",
               {0.24, 0.42, 0.26, 0.32, 0.09});
}

TEST(BoxesReal, Argoverse2TruthLabels) {
    check_real("av2", kData / "argoverse2" / "sensor_val_7fab2350", {0.13, 0.44, 0.26, 0.24, 0.11});
}

}  // namespace
}  // namespace zopp
