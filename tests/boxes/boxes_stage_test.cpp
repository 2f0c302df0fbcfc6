// SPDX-License-Identifier: MIT
// The boxes stage adapter: a run folder without the lift stage's labels is refused with a line
// that names the missing stage; with the test sequence's ground-truth labels it writes
// boxes.json with one track per labelled instance, the counts in the context, and its config
// sections round-trip through JSON.
#include "zopp/pipeline/stages/boxes_stage.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/stages.hpp"

namespace zopp::pipeline {
namespace {

TEST(BoxesStage, WithoutPointsNamesTheLiftStage) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 3);
    io::SequenceReader reader(dir / "seq");
    std::filesystem::create_directories(dir / "run");
    const nlohmann::json config = default_run_config();
    StageContext context{reader, dir / "run", config, false, {}};
    const auto stage = make_boxes_stage();
    try {
        stage->run(context);
        FAIL() << "expected InputError";
    } catch (const io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("run the lift stage first"), std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "run" / "boxes.json"));
}

TEST(BoxesStage, WritesTracksFromGroundTruthLabels) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 4);
    test::write_test_ground_truth(dir / "seq", 4);
    std::filesystem::create_directories(dir / "run");
    std::filesystem::copy(dir / "seq" / "gt" / "points", dir / "run" / "points",
                          std::filesystem::copy_options::recursive);
    io::SequenceReader reader(dir / "seq");
    const nlohmann::json config = default_run_config();
    StageContext context{reader, dir / "run", config, false, {}};
    make_boxes_stage()->run(context);
    const auto tracks = io::read_boxes(dir / "run" / "boxes.json", 4);
    const auto truth = io::read_boxes(dir / "seq" / "gt" / "boxes.json", 4);
    // One track per instance id found in the labels (the test sequence labels the car's points).
    std::set<std::uint32_t> ids;
    for (std::size_t f = 0; f < 4; ++f) {
        for (const auto& l :
             io::read_point_labels(dir / "run" / "points" / (io::frame_stem(f) + ".bin")))
            if (l.instance_id != 0) ids.insert(l.instance_id);
    }
    const std::size_t truth_with_points = ids.size();
    ASSERT_GE(truth_with_points, 1U);
    EXPECT_EQ(tracks.size(), truth_with_points);
    EXPECT_EQ(context.counts.at("tracks"), static_cast<double>(truth_with_points));
    for (const auto& t : tracks) {
        const auto it = std::find_if(truth.begin(), truth.end(),
                                     [&](const core::Track& g) { return g.id == t.id; });
        ASSERT_NE(it, truth.end());
        EXPECT_EQ(t.class_id, it->class_id);
    }
}

// boxes.level_poses (docs/boxes.md, "Poses with a poor z"): on a sequence whose poses are
// consistent the levelling is a no-op (boxes.json byte-identical to off, run.json says so); an
// unknown mode is one config error.
TEST(BoxesStage, LevelPosesLeavesConsistentPosesAloneAndRejectsUnknownModes) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 4);
    test::write_test_ground_truth(dir / "seq", 4);
    io::SequenceReader reader(dir / "seq");
    const auto run_with = [&](const std::string& mode) {
        const std::filesystem::path run = dir / ("run-" + mode);
        std::filesystem::create_directories(run);
        std::filesystem::copy(dir / "seq" / "gt" / "points", run / "points",
                              std::filesystem::copy_options::recursive);
        nlohmann::json config = default_run_config();
        config["boxes"]["level_poses"] = mode;
        StageContext context{reader, run, config, false, {}};
        make_boxes_stage()->run(context);
        std::ifstream in(run / "boxes.json", std::ios::binary);
        return std::make_pair(std::string(std::istreambuf_iterator<char>(in), {}), context.counts);
    };
    const auto [off, off_counts] = run_with("off");
    EXPECT_EQ(off_counts.count("poses_levelled"), 0U);
    for (const std::string mode : {"full", "fuse"}) {
        const auto [levelled, counts] = run_with(mode);
        EXPECT_EQ(levelled, off) << mode;
        EXPECT_EQ(counts.at("poses_levelled"), 0.0) << mode;
        EXPECT_EQ(counts.at("pose_max_dz_mm"), 0.0) << mode;
    }
    EXPECT_THROW((void)run_with("maybe"), io::InputError);
}

TEST(BoxesStage, ConfigRoundTripsAndRejectsBadValues) {
    const nlohmann::json defaults = make_boxes_stage()->default_config();
    ASSERT_TRUE(defaults.contains("boxes"));
    ASSERT_TRUE(defaults.contains("completion"));
    EXPECT_EQ(defaults["boxes"]["criterion"], "closeness");
    EXPECT_EQ(defaults["completion"]["priors"]["car"].size(), 3U);
    const boxes::BoxesConfig c = boxes_config_from(defaults);
    EXPECT_EQ(boxes_config_json(c), defaults["boxes"]);
    EXPECT_EQ(completion_config_json(completion_config_from(defaults)), defaults["completion"]);
    nlohmann::json bad = defaults;
    bad["boxes"]["criterion"] = "rectangle";
    EXPECT_THROW((void)boxes_config_from(bad), io::InputError);
    bad = defaults;
    bad["completion"]["priors"]["road"] = {1.0, 1.0, 1.0};
    EXPECT_THROW((void)completion_config_from(bad), io::InputError);
}

// The key tables (pipeline/config_table.hpp): a missing key keeps the struct's default, a
// degree key is kept in radians, and a wrong type, a negative count, an unknown name or a value
// out of range is one error naming "section.key".
TEST(BoxesStage, ConfigKeysNameTheirSectionAndKey) {
    const nlohmann::json one = {
        {"boxes", {{"angle_step_deg", 2.0}, {"motion", {{"icp_points", 8}}}}}};
    const boxes::BoxesConfig c = boxes_config_from(one);
    EXPECT_DOUBLE_EQ(c.lshape.angle_step_rad, 2.0 * std::numbers::pi / 180.0);
    EXPECT_EQ(c.motion.icp_points, 8U);
    EXPECT_EQ(c.fps_points, boxes::BoxesConfig{}.fps_points);
    EXPECT_EQ(boxes_stage_keys_from(one).labels, LabelSource::kRun);
    EXPECT_EQ(boxes_stage_keys_from({{"boxes", {{"labels", "truth"}}}}).labels,
              LabelSource::kTruth);
    const auto message = [](const nlohmann::json& config) -> std::string {
        try {
            (void)boxes_config_from(config);
            (void)boxes_stage_keys_from(config);
        } catch (const io::InputError& e) {
            return e.what();
        }
        return "(no error)";
    };
    const auto names = [&](const nlohmann::json& config, const std::string& what) {
        const std::string m = message(config);
        EXPECT_NE(m.find(what), std::string::npos) << m;
    };
    names({{"boxes", {{"fps_points", -3}}}}, "boxes.fps_points: expected a non-negative integer");
    names({{"boxes", {{"fps_points", 2}}}}, "boxes.fps_points: must be at least 4");
    names({{"boxes", {{"static_extend", "yes"}}}}, "boxes.static_extend: expected true or false");
    names({{"boxes", {{"criterion", "rectangle"}}}},
          "boxes.criterion: unknown value 'rectangle' (area, closeness, variance)");
    names({{"boxes", {{"labels", "lidar"}}}}, "boxes.labels: unknown value 'lidar' (run, truth)");
    names({{"boxes", {{"motion", {{"icp_keep_fraction", 1.5}}}}}},
          "boxes.motion.icp_keep_fraction: must be in (0, 1]");
    names({{"boxes", {{"smoothing", {{"measurement_sigma_m", "x"}}}}}},
          "boxes.smoothing.measurement_sigma_m: expected a number");
    // Both directions agree on a changed config.
    boxes::BoxesConfig changed;
    changed.lshape.criterion = boxes::LShapeCriterion::kVariance;
    changed.motion.icp_iterations = 3;
    changed.smoothing.linear_fit_half_window = 5;
    const nlohmann::json written = boxes_config_json(changed);
    EXPECT_EQ(written.at("criterion"), "variance");
    EXPECT_EQ(boxes_config_json(boxes_config_from({{"boxes", written}})), written);
}

}  // namespace
}  // namespace zopp::pipeline
