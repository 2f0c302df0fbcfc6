// SPDX-License-Identifier: MIT
// zopp eval end to end: the truth scored against itself, an empty prediction, bad input.
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

using ::testing::HasSubstr;
using zopp::io::Json;

using Result = zopp::test::CliResult;

Result zopp_eval(const zopp::test::TempDir& dir, const std::string& arguments) {
    return zopp::test::run_zopp(dir, "eval " + arguments);
}

class EvalCli : public ::testing::Test {
  protected:
    EvalCli() {
        zopp::test::write_test_sequence(seq_, 3);
        zopp::test::write_test_ground_truth(seq_, 3);
    }
    // A prediction folder that starts as a copy of the truth.
    std::filesystem::path copy_truth() {
        std::filesystem::copy(seq_ / "gt", run_, std::filesystem::copy_options::recursive);
        return run_;
    }
    zopp::test::TempDir dir_;
    std::filesystem::path seq_ = dir_ / "seq";
    std::filesystem::path run_ = dir_ / "run";
};

// Every fraction of the document (recursively) except counts and errors.
void expect_all_fractions(const Json& node, double expected, const std::string& where) {
    if (node.is_object()) {
        for (const auto& [key, value] : node.items()) {
            if (key == "num_gt" || key == "num_points" || key == "id_switches" || key == "misses" ||
                key == "false_positives" || key == "flow_voxels" || key == "flow_epe" ||
                key == "score_cutoff" || key == "iou_threshold" || key == "deta" || key == "assa" ||
                key == "cutoffs" || key == "errors") {  // pr.cutoffs; errors: checked below
                continue;
            }
            expect_all_fractions(value, expected, where + "." + key);
        }
    } else if (node.is_number()) {
        EXPECT_NEAR(node.get<double>(), expected, 1e-9) << where;
    }
}

TEST_F(EvalCli, TruthAgainstItselfScoresOne) {
    const Result r = zopp_eval(dir_, "--gt " + seq_.string() + " --pred " + (seq_ / "gt").string() +
                                         " --json " + (dir_ / "m.json").string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("vehicle"));
    const Json m = zopp::io::load_json_file(dir_ / "m.json", "zopp-metrics/1");
    for (const char* task : {"det", "track", "seg", "seg_camera", "occ"}) {
        ASSERT_TRUE(m.contains(task)) << task;
        expect_all_fractions(m[task], 1.0, task);
    }
    EXPECT_EQ(m["det"]["vehicle"]["range"]["50+"]["l2"]["ap"], nullptr);  // no ground truth there
    EXPECT_EQ(m["det"]["vehicle"]["num_gt"]["l2"], 3);  // the point-less car is don't-care
    // The truth's own box errors: every box matched, every error 0 (docs/metrics.md).
    const Json& errors = m["det"]["vehicle"]["errors"];
    EXPECT_EQ(errors["matched"], 3);
    for (const char* q : {"center_m", "length_m", "width_m", "height_m", "yaw_deg"})
        EXPECT_EQ(errors[q]["mean"], 0.0) << q;
    EXPECT_EQ(m["track"]["vehicle"]["id_switches"], 0);
    EXPECT_EQ(m["occ"]["flow_epe"], 0.0);
    EXPECT_GT(m["occ"]["flow_voxels"].get<int>(), 0);
}

TEST_F(EvalCli, WaymoStrictCountsPredictionsOnPointlessTruth) {
    const Result r = zopp_eval(dir_, "--gt " + seq_.string() + " --pred " + (seq_ / "gt").string() +
                                         " --tasks det,track --waymo-strict --json " +
                                         (dir_ / "m.json").string());
    ASSERT_EQ(r.status, 0) << r.err;
    const Json m = zopp::io::load_json_file(dir_ / "m.json", "zopp-metrics/1");
    // The hidden car's 3 boxes are dropped from the truth but stay in the prediction: 3 FPs
    // among 6 predictions, at every cut-off.
    EXPECT_NEAR(m["det"]["vehicle"]["iou"]["l2"]["ap"].get<double>(), 0.5, 1e-12);
    EXPECT_EQ(m["track"]["vehicle"]["false_positives"], 3);
    EXPECT_NEAR(m["track"]["vehicle"]["mota"].get<double>(), 0.0, 1e-12);
}

TEST_F(EvalCli, EmptyPredictionScoresZero) {
    std::filesystem::create_directories(run_ / "points");
    zopp::io::write_boxes(run_ / "boxes.json", {});
    for (std::size_t f = 0; f < 3; ++f) {
        const auto gt = zopp::io::read_point_labels(seq_ / "gt" / "points" /
                                                    (zopp::io::frame_stem(f) + ".bin"));
        zopp::io::write_point_labels(run_ / "points" / (zopp::io::frame_stem(f) + ".bin"),
                                     std::vector<zopp::core::PointLabel>(gt.size()));
        zopp::io::write_occupancy(run_ / "occupancy" / (zopp::io::frame_stem(f) + ".npz"),
                                  zopp::core::OccupancyGrid::empty(zopp::core::GridSpec{}));
    }
    const Result r = zopp_eval(dir_, "--gt " + seq_.string() + " --pred " + run_.string() +
                                         " --json " + (dir_ / "m.json").string());
    ASSERT_EQ(r.status, 0) << r.err;
    const Json m = zopp::io::load_json_file(dir_ / "m.json", "zopp-metrics/1");
    EXPECT_EQ(m["det"]["vehicle"]["iou"]["l2"]["ap"], 0.0);
    EXPECT_EQ(m["det"]["vehicle"]["distance"]["mean"]["ap"], 0.0);
    EXPECT_EQ(m["track"]["vehicle"]["hota"], 0.0);
    EXPECT_EQ(m["seg"]["miou"], 0.0);
    EXPECT_EQ(m["occ"]["iou"]["car"], 0.0);
}

void expect_bad(const Result& r, const std::string& message) {
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
}

TEST_F(EvalCli, BadInput) {
    const std::string args = "--gt " + seq_.string() + " --pred " + copy_truth().string();
    std::filesystem::remove(run_ / "points" / "000001.bin");
    expect_bad(zopp_eval(dir_, args + " --tasks seg"), "run/points/000001.bin: file not found");

    zopp::io::write_point_labels(run_ / "points" / "000001.bin", {{1, 0, 0}});
    expect_bad(zopp_eval(dir_, args + " --tasks seg"),
               "run/points/000001.bin: has labels for 1 points, the frame has 101");

    Json boxes = zopp::io::load_json_file(run_ / "boxes.json", "zopp-boxes/1");
    boxes["tracks"][0]["boxes"][1]["size"] = {4.5, -1.0, 1.6};
    zopp::io::write_json_atomic(run_ / "boxes.json", boxes);
    expect_bad(zopp_eval(dir_, args + " --tasks det"),
               "run/boxes.json: tracks[0].boxes[1].size: length, width, height must be > 0");

    boxes["tracks"][0]["boxes"][1]["size"] = {4.5, 1.9, 1.6};
    boxes["tracks"][1]["class"] = "spaceship";
    zopp::io::write_json_atomic(run_ / "boxes.json", boxes);
    expect_bad(zopp_eval(dir_, args + " --tasks det"), "\"spaceship\" is not a thing class");

    std::string text = zopp::io::read_file_text(seq_ / "gt" / "boxes.json");
    text.replace(text.find("\"center\": ["), 11, "\"center\": [NaN, ");
    zopp::io::write_text_atomic(run_ / "boxes.json", text);
    expect_bad(zopp_eval(dir_, args + " --tasks det"), "run/boxes.json: not valid JSON");

    std::filesystem::remove(run_ / "occupancy" / "000002.npz");
    expect_bad(zopp_eval(dir_, args + " --tasks occ"), "run/occupancy/000002.npz: file not found");

    EXPECT_EQ(zopp_eval(dir_, args + " --tasks det,speed").status, 2);
    EXPECT_EQ(zopp_eval(dir_, "--gt " + seq_.string()).status, 2);
}

}  // namespace

namespace {

Result zopp_cmd(const zopp::test::TempDir& dir, const std::string& arguments) {
    return zopp::test::run_zopp(dir, arguments);
}

TEST_F(EvalCli, RenderDrawsTruthAndRun) {
    const auto run = copy_truth();
    const Result r = zopp_cmd(dir_, "render " + seq_.string() + " " + run.string() + " --out " +
                                        (dir_ / "pics").string() + " --frames 0,2");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir_ / "pics" / "index.html"));
    EXPECT_FALSE(std::filesystem::exists(dir_ / "pics" / "000001"));  // not asked for
    for (const char* name : {"FRONT.png", "FRONT_LEFT.png", "bev.png", "occupancy.png"}) {
        const auto image = zopp::io::read_image8(dir_ / "pics" / "000002" / name);
        // Not blank: several colours, and at least 1% of the pixels differ from the first.
        const std::set<std::uint8_t> levels(image.pixels.begin(), image.pixels.end());
        EXPECT_GE(levels.size(), 3U) << name;
        std::size_t differing = 0;
        for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
            differing +=
                image.pixels[i] != image.pixels[0] || image.pixels[i + 1] != image.pixels[1] ? 1U
                                                                                             : 0U;
        }
        EXPECT_GT(differing * 100, image.pixels.size() / 3) << name;
    }
    // The camera picture stacks truth over run: twice the image height, plus a 4 px gap.
    EXPECT_EQ(zopp::io::read_image8(dir_ / "pics" / "000000" / "FRONT.png").height_px,
              2 * (48 + 4));
}

TEST_F(EvalCli, RenderRefusesBadInput) {
    const auto run = copy_truth();
    EXPECT_EQ(zopp_cmd(dir_, "render " + seq_.string() + " --out " + (dir_ / "p").string() +
                                 " --frames 7")
                  .status,
              2);
    EXPECT_EQ(zopp_cmd(dir_, "render " + seq_.string() + " --out " + (dir_ / "p").string() +
                                 " --frames 2-1")
                  .status,
              2);
    // A run made from another sequence.
    const std::string run_json =
        "{\"format\": \"zopp-run/1\", \"zopp_version\": \"0.1.0\", \"sequence\": {\"path\": "
        "\"/elsewhere\", "
        "\"name\": \"other\", \"fingerprint\": \"0000000000000000\"}, \"config\": {}, \"threads\": "
        "0, \"stages\": {}}";
    zopp::io::write_text_atomic(run / "run.json", run_json);
    const Result r = zopp_cmd(
        dir_, "render " + seq_.string() + " " + run.string() + " --out " + (dir_ / "p").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_THAT(
        r.err,
        HasSubstr("run/run.json: this run was made from another sequence ('other' at /elsewhere)"));
    const Result e = zopp_eval(dir_, "--gt " + seq_.string() + " --pred " + run.string());
    EXPECT_EQ(e.status, 1);
    EXPECT_THAT(e.err, HasSubstr("this run was made from another sequence"));
}

}  // namespace
