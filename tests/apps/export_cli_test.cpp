// SPDX-License-Identifier: MIT
// zopp export end to end on the synthetic drive: its truth, taken as a run's boxes, exported to
// KITTI tracking (and nuScenes), read back by zopp convert, scores AP = 1 against itself in zopp
// eval; the MCAP has one message per frame on each channel; bad input fails cleanly.
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/export/mcap_reader.hpp"
#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp {
namespace {

namespace fs = std::filesystem;
using test::run_zopp;
using ::testing::HasSubstr;

constexpr int kFrames = 6;

class ExportCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir();
        const auto synth =
            run_zopp(*dir_, "synth --out " + path("seq") + " --frames " + std::to_string(kFrames));
        ASSERT_EQ(synth.status, 0) << synth.err;
        // The truth as a run's boxes: a prediction that is exactly right.
        fs::create_directories(*dir_ / "run");
        fs::copy_file(*dir_ / "seq" / "gt" / "boxes.json", *dir_ / "run" / "boxes.json");
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static std::string path(const std::string& name) { return (*dir_ / name).string(); }
    static test::TempDir* dir_;
};
test::TempDir* ExportCli::dir_ = nullptr;

// Every detection group with ground truth has AP = 1 at L2 (every box) in metrics.json.
void expect_perfect(const fs::path& metrics_json, std::size_t min_groups) {
    const io::Json metrics = io::load_json_file(metrics_json, "");
    std::size_t groups = 0;
    for (const auto& [group, m] : metrics["det"].items()) {
        if (!m.contains("iou") || m["iou"]["l2"]["ap"].is_null()) continue;
        ++groups;
        EXPECT_NEAR(m["iou"]["l2"]["ap"].get<double>(), 1.0, 1e-9) << group;
    }
    EXPECT_GE(groups, min_groups);
}

TEST_F(ExportCli, KittiTrackingReadBackScoresApOne) {
    const auto exported = run_zopp(*dir_, "export " + path("run") + " --sequence " + path("seq") +
                                              " --to kitti-tracking,mcap --out " + path("e1"));
    ASSERT_EQ(exported.status, 0) << exported.err;
    const auto converted =
        run_zopp(*dir_, "convert --from kitti " + path("e1/kitti-tracking/training") + " --out " +
                            path("k"));
    ASSERT_EQ(converted.status, 0) << converted.err;
    EXPECT_EQ(io::read_boxes(*dir_ / "k" / "0000" / "gt" / "boxes.json").size(),
              io::read_boxes(*dir_ / "run" / "boxes.json").size());
    const auto eval = run_zopp(*dir_, "eval --gt " + path("k/0000") + " --pred " + path("run") +
                                          " --tasks det --json " + path("k.json"));
    ASSERT_EQ(eval.status, 0) << eval.err;
    expect_perfect(*dir_ / "k.json", 3);

    const test::McapSummary mcap =
        test::read_mcap(io::read_file_bytes(*dir_ / "e1" / "mcap" / "run.mcap"));
    std::set<std::string> names;
    for (const auto& [id, name] : mcap.schemas)
        names.insert(name);
    EXPECT_EQ(names, (std::set<std::string>{"foxglove.FrameTransform", "foxglove.PointCloud",
                                            "foxglove.SceneUpdate"}));
    for (const auto& [id, topic] : mcap.topics)
        EXPECT_EQ(mcap.messages.at(id), static_cast<std::uint64_t>(kFrames)) << topic;
    EXPECT_EQ(mcap.statistics_messages, 3U * kFrames);
}

TEST_F(ExportCli, NuscenesReadBackScoresApOne) {
    // Only the classes nuScenes names one to one (sign, pole, traffic light have no nuScenes
    // class; riders become their cycle), so that the truth survives the trip unchanged.
    std::vector<core::Track> tracks = io::read_boxes(*dir_ / "run" / "boxes.json");
    std::erase_if(tracks, [](const core::Track& t) {
        using core::ClassId;
        const ClassId c = t.class_id;
        return !(c == ClassId::kCar || c == ClassId::kTruck || c == ClassId::kBus ||
                 c == ClassId::kOtherVehicle || c == ClassId::kPedestrian ||
                 c == ClassId::kBicycle || c == ClassId::kMotorcycle ||
                 c == ClassId::kConstructionCone || c == ClassId::kBarrier);
    });
    ASSERT_FALSE(tracks.empty());
    io::write_boxes(*dir_ / "run_nu" / "boxes.json", tracks);
    const auto exported = run_zopp(*dir_, "export " + path("run_nu") + " --sequence " +
                                              path("seq") + " --to nuscenes --out " + path("e2"));
    ASSERT_EQ(exported.status, 0) << exported.err;
    const auto converted =
        run_zopp(*dir_, "convert --from nuscenes " + path("e2/mmdet3d") + " --out " + path("n"));
    ASSERT_EQ(converted.status, 0) << converted.err;
    const auto eval = run_zopp(*dir_, "eval --gt " + path("n") + " --pred " + path("run_nu") +
                                          " --tasks det --json " + path("n.json"));
    ASSERT_EQ(eval.status, 0) << eval.err;
    expect_perfect(*dir_ / "n.json", 2);
}

TEST_F(ExportCli, BadInputFailsWithOneLineAndNoOutput) {
    fs::create_directories(*dir_ / "full");
    io::write_text_atomic(*dir_ / "full" / "x", "x");
    const auto busy = run_zopp(*dir_, "export " + path("run") + " --sequence " + path("seq") +
                                          " --to waymo --out " + path("full"));
    EXPECT_EQ(busy.status, 1);
    EXPECT_THAT(busy.err, HasSubstr("refusing to overwrite"));
    const auto unknown =
        run_zopp(*dir_, "export " + path("run") + " --to kitty --out " + path("u"));
    EXPECT_EQ(unknown.status, 2);
    EXPECT_THAT(unknown.err, HasSubstr("unknown format 'kitty'"));
    // No run.json and no --sequence: the error names run.json and says what to do.
    const auto no_sequence =
        run_zopp(*dir_, "export " + path("run") + " --to waymo --out " + path("v"));
    EXPECT_EQ(no_sequence.status, 1);
    EXPECT_THAT(no_sequence.err, HasSubstr("--sequence"));
    // No per-point labels in the run: the per-point formats say so, and nothing is left behind.
    const auto no_points = run_zopp(*dir_, "export " + path("run") + " --sequence " + path("seq") +
                                               " --to semantickitti --out " + path("w"));
    EXPECT_EQ(no_points.status, 1);
    EXPECT_THAT(no_points.err, HasSubstr("lift stage"));
    EXPECT_FALSE(fs::exists(*dir_ / "w"));
}

}  // namespace
}  // namespace zopp
