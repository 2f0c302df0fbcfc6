// SPDX-License-Identifier: MIT
// vision.backend=torch end to end through the zopp binary, with the known-answer stand-ins of
// tests/nn/make_models.py: every stage on a synthetic drive (scored by zopp eval), the same
// outputs at 1 and 2 threads, the real nuScenes keyframe, and zopp models check.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

namespace fs = std::filesystem;
using zopp::test::run_zopp;
using Json = nlohmann::json;

const fs::path kModels = ZOPP_TEST_MODELS;
const fs::path kKeyframe =
    fs::path(ZOPP_SHARED_DATA) / "nuscenes" / "scene-0061_keyframe_mmdet3d_demo";

std::string torch_settings() {
    return " --set vision.backend=torch --set vision.detector=" +
           (kModels / "detector.pt").string() +
           " --set vision.segmenter=" + (kModels / "segmenter.pt").string() +
           " --set vision.tracker.detect_every=3";
}

class VisionTorchCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new zopp::test::TempDir();
        zopp::io::write_text_atomic(*dir_ / "small.yaml",
                                    "name: small\n"
                                    "lidar: {beams: 32, azimuth_steps: 600}\n"
                                    "cameras: {width_px: 160, height_px: 100}\n"
                                    "occupancy: {voxel_m: 0.8}\n");
        const auto r = run_zopp(*dir_, "synth --out " + seq().string() + " --frames 6 --scenario " +
                                           (*dir_ / "small.yaml").string());
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static fs::path seq() { return *dir_ / "seq"; }
    static zopp::test::TempDir* dir_;
};
zopp::test::TempDir* VisionTorchCli::dir_ = nullptr;

TEST_F(VisionTorchCli, EveryStageRunsAndTheMasksAreScored) {
    const fs::path run = *dir_ / "run";
    const auto r =
        run_zopp(*dir_, "run " + seq().string() + " --out " + run.string() + torch_settings());
    ASSERT_EQ(r.status, 0) << r.err;
    const Json record = Json::parse(zopp::io::read_file_text(run / "run.json"));
    for (const char* stage : {"vision", "associate", "lift", "boxes", "occupancy"})
        EXPECT_TRUE(record["stages"].contains(stage)) << stage;
    const Json& counts = record["stages"]["vision"]["counts"];
    EXPECT_EQ(counts["backend_torch"], 1.0);
    EXPECT_GT(counts["detections"].get<double>(), 0.0);
    EXPECT_GT(counts["seconds_encoder"].get<double>(), 0.0);
    EXPECT_GT(counts["tracks"].get<double>(), 0.0);
    const fs::path metrics = *dir_ / "metrics.json";
    const auto e = run_zopp(*dir_, "eval --gt " + seq().string() + " --pred " + run.string() +
                                       " --tasks assoc,seg --json " + metrics.string());
    ASSERT_EQ(e.status, 0) << e.err;
    const Json m = Json::parse(zopp::io::read_file_text(metrics));
    // The figure, for the record (docs/vision.md): synth's objects are mostly unsaturated
    // (grey, white, black paint), so the saturated-colour stand-in finds little of them; the
    // stand-ins' mask quality is checked where the answer is known (nn_tests).
    std::printf("torch stand-ins on synth (6 frames): %s\n", e.out.c_str());
    for (const char* key : {"recall", "mask_iou"}) {
        EXPECT_GE(m["assoc"][key].get<double>(), 0.0);
        EXPECT_LE(m["assoc"][key].get<double>(), 1.0);
    }
    EXPECT_TRUE(m.contains("seg"));
    // Resume: unchanged models keep the stage; a touched model file redoes it.
    const auto again = run_zopp(*dir_, "run " + seq().string() + " --out " + run.string() +
                                           torch_settings() + " --until vision");
    EXPECT_NE(again.err.find("vision     kept from the last run"), std::string::npos) << again.err;
}

TEST_F(VisionTorchCli, SameOutputsWithOneOrTwoThreads) {
    const fs::path one = *dir_ / "one";
    const fs::path two = *dir_ / "two";
    ASSERT_EQ(run_zopp(*dir_, "run " + seq().string() + " --out " + one.string() +
                                  torch_settings() + " --until vision --threads 1")
                  .status,
              0);
    ASSERT_EQ(run_zopp(*dir_, "run " + seq().string() + " --out " + two.string() +
                                  torch_settings() + " --until vision --threads 2")
                  .status,
              0);
    EXPECT_EQ(zopp::io::read_file_text(one / "masks" / "vision_tracks.json"),
              zopp::io::read_file_text(two / "masks" / "vision_tracks.json"));
    const zopp::io::SequenceReader sequence(seq());
    for (const auto& camera : sequence.info().cameras)
        for (std::size_t f = 0; f < sequence.frame_count(); ++f)
            EXPECT_EQ(zopp::io::read_file_bytes(
                          zopp::io::instance_mask_path(one / "masks", camera.name, f)),
                      zopp::io::read_file_bytes(
                          zopp::io::instance_mask_path(two / "masks", camera.name, f)));
}

TEST_F(VisionTorchCli, MissingOrBadModelsAreOneClearError) {
    const auto r =
        run_zopp(*dir_, "run " + seq().string() + " --out " + (*dir_ / "bad").string() +
                            " --set vision.backend=torch --set vision.detector=" +
                            (kModels / "bad_rank.pt").string() +
                            " --set vision.segmenter=" + (kModels / "segmenter.pt").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("bad_rank.pt: detector forward: output 'boxes' must be float32"),
              std::string::npos)
        << r.err;
    const auto none =
        run_zopp(*dir_, "run " + seq().string() + " --out " + (*dir_ / "none").string() +
                            " --set vision.backend=torch");
    EXPECT_EQ(none.status, 1);
    EXPECT_NE(none.err.find("needs vision.detector and vision.segmenter"), std::string::npos)
        << none.err;
}

TEST_F(VisionTorchCli, ModelsCheckReportsEachFile) {
    const auto ok = run_zopp(*dir_, "models check " + (kModels / "detector.pt").string() + " " +
                                        (kModels / "segmenter.pt").string());
    ASSERT_EQ(ok.status, 0) << ok.err;
    EXPECT_NE(
        ok.out.find("detector.pt: ok, zopp-detector/1 (input [1, 3, 256, 256], 1 prompt(s): car)"),
        std::string::npos)
        << ok.out;
    EXPECT_NE(ok.out.find("segmenter.pt: ok, zopp-segmenter/1"), std::string::npos) << ok.out;
    const auto bad = run_zopp(*dir_, "models check " + (kModels / "bad_missing.pt").string() + " " +
                                         (kModels / "detector.pt").string());
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.err.find("missing output 'labels'"), std::string::npos) << bad.err;
    EXPECT_NE(bad.out.find("detector.pt: ok"), std::string::npos) << bad.out;
}

TEST(VisionTorchNuScenes, EveryStageRunsOnTheRealKeyframe) {
    if (!fs::exists(kKeyframe)) GTEST_SKIP() << "no nuScenes sample at " << kKeyframe;
    zopp::test::TempDir dir;
    const auto c = run_zopp(
        dir, "convert --from nuscenes " + kKeyframe.string() + " --out " + (dir / "seq").string());
    ASSERT_EQ(c.status, 0) << c.err;
    const auto r = run_zopp(dir, "run " + (dir / "seq").string() + " --out " +
                                     (dir / "run").string() + torch_settings());
    ASSERT_EQ(r.status, 0) << r.err;
    std::printf("%s", r.err.c_str());
    const Json record = Json::parse(zopp::io::read_file_text(dir / "run" / "run.json"));
    for (const char* stage : {"vision", "associate", "lift", "boxes", "occupancy"})
        EXPECT_TRUE(record["stages"].contains(stage)) << stage;
    const zopp::io::SequenceReader sequence(dir / "seq");
    EXPECT_EQ(sequence.info().cameras.size(), 6u);
    const auto table =
        zopp::io::read_mask_tracks(dir / "run" / "masks" / "vision_tracks.json", sequence.info());
    EXPECT_EQ(table.cameras.size(), 6u);
}

}  // namespace
