// SPDX-License-Identifier: MIT
// The lift stage on the synthetic world: masks/ copied from a sequence's ground truth (the ideal
// 2D case) give points/ that agree with the ground-truth point labels; non-finite points are
// counted; masks of another sequence (wrong sizes) are a clear error naming the file.
#include "zopp/pipeline/stages/lift_stage.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/stages.hpp"

namespace zopp::pipeline {
namespace {

namespace fs = std::filesystem;

class LiftStageTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir;
        const test::CliResult r =
            test::run_zopp(*dir_, "synth --out " + (dir_->path() / "seq").string() + " --frames 2");
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    // A fresh run folder with the ground truth's masks.
    fs::path make_run(const std::string& name) {
        const fs::path run = dir_->path() / name;
        fs::create_directories(run);
        fs::copy(dir_->path() / "seq" / "gt" / "masks", run / "masks", fs::copy_options::recursive);
        return run;
    }
    std::map<std::string, double> run_stage(const io::SequenceReader& sequence,
                                            const fs::path& run) {
        const nlohmann::json config = default_run_config();
        StageContext context{sequence, run, config, false, {}};
        make_lift_stage()->run(context);
        return context.counts;
    }
    static test::TempDir* dir_;
};
test::TempDir* LiftStageTest::dir_ = nullptr;

TEST_F(LiftStageTest, IdealMasksGiveTheGroundTruthLabels) {
    const io::SequenceReader sequence(dir_->path() / "seq");
    const fs::path run = make_run("ideal");
    const std::map<std::string, double> counts = run_stage(sequence, run);
    EXPECT_EQ(counts.at("points_non_finite_skipped"), 0.0);
    EXPECT_GT(counts.at("points_parallax_removed"), 0.0);
    EXPECT_GT(counts.at("points_labeled"), 0.5 * counts.at("points_in_view"));
    std::size_t car_tp = 0;
    std::size_t car_fp = 0;
    std::size_t car_fn_in_view = 0;
    std::size_t agree = 0;
    std::size_t labeled = 0;
    const auto car = static_cast<std::uint16_t>(core::ClassId::kCar);
    for (std::size_t f = 0; f < sequence.frame_count(); ++f) {
        const fs::path name = io::frame_stem(f) + ".bin";
        const auto gt = io::read_point_labels(dir_->path() / "seq" / "gt" / "points" / name);
        const auto pred = io::read_point_labels(run / "points" / name, gt.size());
        for (std::size_t i = 0; i < gt.size(); ++i) {
            if (pred[i].class_id != 0) {
                ++labeled;
                agree += pred[i].class_id == gt[i].class_id ? 1U : 0U;
            }
            if (pred[i].class_id == car) {
                if (gt[i].class_id == car && gt[i].instance_id == pred[i].instance_id) {
                    ++car_tp;
                } else {
                    ++car_fp;
                }
            } else if (gt[i].class_id == car && pred[i].class_id != 0) {
                ++car_fn_in_view;
            }
        }
    }
    ASSERT_GT(car_tp, 1000U);
    // Ideal 2D masks: the labels lifted to points are nearly all right.
    EXPECT_GT(static_cast<double>(car_tp) / static_cast<double>(car_tp + car_fp + car_fn_in_view),
              0.9);
    EXPECT_GT(static_cast<double>(agree) / static_cast<double>(labeled), 0.9);
}

TEST_F(LiftStageTest, NonFinitePointsAreCountedNotFatal) {
    const fs::path seq = dir_->path() / "seq_nan";
    fs::copy(dir_->path() / "seq", seq, fs::copy_options::recursive);
    const io::SequenceReader sequence(seq);
    const fs::path lidar = io::lidar_file(seq, 1, sequence.info().lidars[0].name);
    core::PointCloud cloud = io::read_lidar_file(lidar);
    cloud.points[5].x = std::numeric_limits<float>::quiet_NaN();
    cloud.points[9].y = std::numeric_limits<float>::infinity();
    io::write_lidar_file(lidar, cloud);
    const fs::path run = make_run("nan");
    const std::map<std::string, double> counts = run_stage(sequence, run);
    EXPECT_EQ(counts.at("points_non_finite_skipped"), 2.0);
    const auto labels = io::read_point_labels(run / "points" / "000001.bin", cloud.size());
    EXPECT_EQ(labels[5].class_id, 0U);
    EXPECT_EQ(labels[9].class_id, 0U);
}

TEST_F(LiftStageTest, MasksOfAnotherSequenceAreAClearError) {
    const io::SequenceReader sequence(dir_->path() / "seq");
    const fs::path run = make_run("wrong_size");
    const std::string camera = sequence.info().cameras[1].name;
    const fs::path mask = run / "masks" / camera / "000001.png";
    io::Image16 small;
    small.width_px = 64;
    small.height_px = 48;
    small.pixels.assign(64 * 48, 0U);
    io::write_png16(mask, small);
    try {
        (void)run_stage(sequence, run);
        FAIL() << "expected an InputError";
    } catch (const io::InputError& e) {
        EXPECT_EQ(e.file(), mask);
        EXPECT_NE(std::string(e.what()).find("64x48"), std::string::npos) << e.what();
    }
}

TEST_F(LiftStageTest, MissingTracksFileIsAnInputError) {
    const io::SequenceReader sequence(dir_->path() / "seq");
    const fs::path run = dir_->path() / "no_masks";
    fs::create_directories(run);
    EXPECT_THROW((void)run_stage(sequence, run), io::InputError);
}

TEST(LiftConfig, DefaultsComeFromTheStructAndBadValuesAreRefused) {
    const nlohmann::json d = lift_default_config();
    EXPECT_EQ(d.at("kernel_px"), 15);
    EXPECT_EQ(d.at("step_h_px"), 10);
    EXPECT_EQ(d.at("step_v_px"), 5);
    EXPECT_DOUBLE_EQ(d.at("depth_ratio").get<double>(), 0.25);
    EXPECT_EQ(d.at("parallax_filter"), true);
    const lift::LiftConfig c = lift_config_from_json(d);
    EXPECT_EQ(c.parallax.kernel_px, 15);
    nlohmann::json bad = d;
    bad["kernel_px"] = 0;
    EXPECT_THROW((void)lift_config_from_json(bad), io::InputError);
    bad = d;
    bad["dbscan_keep"] = "some";
    EXPECT_THROW((void)lift_config_from_json(bad), io::InputError);
    // The size filter: on, margin 1.5; a margin under 1 would reject objects within their
    // class's physical limit.
    EXPECT_EQ(d.at("size_filter"), true);
    EXPECT_DOUBLE_EQ(d.at("size_margin").get<double>(), 1.5);
    EXPECT_TRUE(c.size_filter);
    bad = d;
    bad["size_margin"] = 0.9;
    EXPECT_THROW((void)lift_config_from_json(bad), io::InputError);
    bad["size_margin"] = 2.0;
    bad["size_filter"] = false;
    const lift::LiftConfig off = lift_config_from_json(bad);
    EXPECT_FALSE(off.size_filter);
    EXPECT_DOUBLE_EQ(off.size_margin, 2.0);
    // The depth-gap filter: on by default, and the key switches it.
    EXPECT_EQ(d.at("depth_gap_filter"), true);
    EXPECT_TRUE(c.depth_gap_filter);
    bad["depth_gap_filter"] = false;
    EXPECT_FALSE(lift_config_from_json(bad).depth_gap_filter);
    EXPECT_TRUE(default_run_config().contains("lift"));
}

TEST(LiftConfig, MissingKeysKeepTheDefaultAndErrorsNameTheKey) {
    // The for_each_key idiom (pipeline/config_table.hpp): a section that names one key changes
    // that key alone; a wrong type, a negative count or an unknown name is one error naming
    // "lift.KEY".
    const lift::LiftConfig one = lift_config_from_json({{"dbscan_min_points", 7}});
    EXPECT_EQ(one.dbscan.min_points, 7U);
    EXPECT_EQ(one.parallax.kernel_px, lift::LiftConfig{}.parallax.kernel_px);
    EXPECT_EQ(one.dbscan_keep, lift::LiftConfig{}.dbscan_keep);
    const auto message = [](const nlohmann::json& section) -> std::string {
        try {
            (void)lift_config_from_json(section);
        } catch (const io::InputError& e) {
            return e.what();
        }
        return "(no error)";
    };
    EXPECT_NE(message({{"dbscan_min_points", -1}}).find("lift.dbscan_min_points"),
              std::string::npos);
    EXPECT_NE(message({{"ground_filter", 3}}).find("lift.ground_filter: expected true or false"),
              std::string::npos);
    EXPECT_NE(message({{"dbscan_keep", "some"}}).find("lift.dbscan_keep: unknown value 'some'"),
              std::string::npos);
    EXPECT_NE(message({{"dbscan_eps_quantile", 1.5}}).find("lift.dbscan_eps_quantile"),
              std::string::npos);
    // Both directions agree: every key written is read back to the same value.
    lift::LiftConfig changed;
    changed.dbscan.min_points = 9;
    changed.dbscan_keep = lift::ClusterKeep::kLargest;
    changed.ground.max_slope = 0.1;
    const nlohmann::json written = lift_config_to_json(changed);
    EXPECT_EQ(written.at("dbscan_keep"), "largest");
    EXPECT_EQ(lift_config_to_json(lift_config_from_json(written)), written);
}

}  // namespace
}  // namespace zopp::pipeline
