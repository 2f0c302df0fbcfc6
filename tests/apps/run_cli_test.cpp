// SPDX-License-Identifier: MIT
// zopp run and zopp demo on the real binary: every stage's outputs on a tiny synthetic drive,
// resume (a second run redoes nothing; a changed setting redoes that stage and the ones after
// it), the settings contract, and one clear line with the right exit status for bad input.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using zopp::test::run_zopp;

// A small world, so the tests stay fast: fewer rays and pixels, coarser occupancy.
std::string tiny_scenario(const zopp::test::TempDir& dir) {
    const fs::path path = dir / "tiny.yaml";
    zopp::io::write_text_atomic(path,
                                "name: tiny\n"
                                "lidar: {beams: 32, azimuth_steps: 600}\n"
                                "cameras: {width_px: 192, height_px: 128}\n"
                                "occupancy: {voxel_m: 0.8}\n");
    return path.string();
}

class RunCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new zopp::test::TempDir();
        const auto synth = run_zopp(*dir_, "synth --out " + (*dir_ / "seq").string() +
                                               " --frames 6 --scenario " + tiny_scenario(*dir_));
        ASSERT_EQ(synth.status, 0) << synth.err;
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static std::string seq() { return (*dir_ / "seq").string(); }
    static zopp::test::TempDir* dir_;
};
zopp::test::TempDir* RunCli::dir_ = nullptr;

TEST_F(RunCli, PrintConfigShowsEveryStageSection) {
    const auto result = run_zopp(*dir_, "run --print-config");
    ASSERT_EQ(result.status, 0) << result.err;
    const nlohmann::json config = nlohmann::json::parse(result.out);
    for (const char* section : {"vision", "associate", "prompts", "lift", "boxes", "occupancy"})
        EXPECT_TRUE(config.contains(section)) << section;
}

TEST_F(RunCli, RunsEveryStageThenResumes) {
    // The tiny world's occupancy truth has 0.8 m voxels; the run's grid must match it.
    const std::string run = (*dir_ / "run").string() + " --set occupancy.voxel_m=0.8";
    const auto first = run_zopp(*dir_, "run " + seq() + " --out " + run);
    ASSERT_EQ(first.status, 0) << first.err;
    const fs::path run_dir = *dir_ / "run";
    EXPECT_TRUE(fs::exists(run_dir / "run.json"));
    EXPECT_TRUE(fs::exists(run_dir / "masks" / "tracks.json"));
    EXPECT_TRUE(fs::exists(run_dir / "points" / "000005.bin"));
    EXPECT_TRUE(fs::exists(run_dir / "boxes.json"));
    EXPECT_TRUE(fs::exists(run_dir / "occupancy" / "000005.npz"));

    // Nothing changed: every stage is kept.
    const auto second = run_zopp(*dir_, "run " + seq() + " --out " + run);
    ASSERT_EQ(second.status, 0) << second.err;
    for (const char* stage : {"vision", "associate", "lift", "boxes", "occupancy"})
        EXPECT_THAT(second.err, HasSubstr(std::string(stage)));
    EXPECT_THAT(second.err, Not(HasSubstr(" s  ")));  // no stage reports a new timing

    // A lift setting: vision and associate kept, lift and everything after redone.
    const auto third =
        run_zopp(*dir_, "run " + seq() + " --out " + run + " --set lift.parallax_filter=false");
    ASSERT_EQ(third.status, 0) << third.err;
    EXPECT_THAT(third.err, HasSubstr("associate  kept"));
    EXPECT_THAT(third.err, Not(HasSubstr("lift       kept")));
    EXPECT_THAT(third.err, Not(HasSubstr("occupancy  kept")));

    // The run scores against the truth.
    const auto eval = run_zopp(*dir_, "eval --gt " + seq() + " --pred " + run_dir.string());
    EXPECT_EQ(eval.status, 0) << eval.err;
}

TEST_F(RunCli, BadSettingsAndStagesAreClearErrors) {
    const std::string run = (*dir_ / "bad-run").string();
    auto result = run_zopp(*dir_, "run " + seq() + " --out " + run + " --set lift.kernel_pz=3");
    EXPECT_EQ(result.status, 1);
    EXPECT_THAT(result.err, HasSubstr("--set: lift.kernel_pz: unknown setting"));
    result = run_zopp(*dir_, "run " + seq() + " --out " + run + " --until nosuch");
    EXPECT_EQ(result.status, 2);
    EXPECT_THAT(result.err, HasSubstr("unknown stage 'nosuch'"));
    result = run_zopp(*dir_, "run " + (*dir_ / "missing").string() + " --out " + run);
    EXPECT_EQ(result.status, 1);
    EXPECT_THAT(result.err, HasSubstr("missing"));
    result = run_zopp(*dir_, "run " + seq());
    EXPECT_EQ(result.status, 2);
}

TEST_F(RunCli, DemoRunsEverythingAndPrintsMetrics) {
    const std::string out = (*dir_ / "demo").string();
    const auto result =
        run_zopp(*dir_, "demo --out " + out + " --frames 4 --scenario " + tiny_scenario(*dir_));
    ASSERT_EQ(result.status, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("Key metrics"));
    EXPECT_THAT(result.out, HasSubstr("vehicle AP"));
    EXPECT_TRUE(fs::exists(fs::path(out) / "run" / "metrics.json"));
    EXPECT_TRUE(fs::exists(fs::path(out) / "report" / "index.html"));
    // Again: the drive and every stage are kept.
    const auto again =
        run_zopp(*dir_, "demo --out " + out + " --frames 4 --scenario " + tiny_scenario(*dir_));
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_THAT(again.err, HasSubstr("synth     kept"));
}

}  // namespace
