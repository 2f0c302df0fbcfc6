// SPDX-License-Identifier: MIT
#include "zopp/pipeline/runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/pipeline/run_record.hpp"

namespace zopp::pipeline {
namespace {

using ::testing::HasSubstr;

// A stage that writes <name>.txt (its config section and the previous stage's output) and
// counts how often it really ran.
class RecordingStage : public Stage {
  public:
    RecordingStage(std::string name, std::string upstream)
        : name_(std::move(name)), upstream_(std::move(upstream)) {}
    std::string_view name() const override { return name_; }
    std::vector<std::string> config_sections() const override { return {name_}; }
    nlohmann::json default_config() const override { return {{name_, {{"k", 0}}}}; }
    std::vector<std::filesystem::path> outputs(const core::SequenceInfo&) const override {
        return {name_ + ".txt"};
    }
    void run(StageContext& context) const override {
        ++runs;
        sync_was_deferred = io::sync_deferred();
        if (fail) throw io::InputError(context.run_dir / (name_ + ".txt"), "simulated failure");
        std::string text = context.config[name_].dump();
        if (!upstream_.empty()) text += io::read_file_text(context.run_dir / (upstream_ + ".txt"));
        io::write_text_atomic(context.run_dir / (name_ + ".txt"), text);
        context.counts["frames"] = static_cast<double>(context.sequence.frame_count());
    }
    mutable int runs = 0;
    mutable bool sync_was_deferred = false;
    bool fail = false;

  private:
    std::string name_;
    std::string upstream_;
};

class RunnerTest : public ::testing::Test {
  protected:
    RunnerTest() {
        test::write_test_sequence(dir_ / "seq", 2);
        options_.sequence = dir_ / "seq";
        options_.out = dir_ / "run";
        options_.config = {{"a", {{"k", 1}}}, {"b", {{"k", 2}}}, {"c", {{"k", 3}}}};
    }
    RunReport run() { return run_pipeline(stages_, options_); }
    std::vector<int> runs() const { return {a_.runs, b_.runs, c_.runs}; }

    test::TempDir dir_;
    RecordingStage a_{"a", ""};
    RecordingStage b_{"b", "a"};
    RecordingStage c_{"c", "b"};
    std::vector<const Stage*> stages_{&a_, &b_, &c_};
    RunOptions options_;
};

TEST_F(RunnerTest, SecondRunReusesEverything) {
    const RunReport first = run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 1, 1}));
    ASSERT_EQ(first.stages.size(), 3U);
    EXPECT_FALSE(first.stages[0].reused);
    const RunReport second = run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 1, 1}));
    EXPECT_TRUE(second.stages[2].reused);
    EXPECT_EQ(second.stages[2].counts.at("frames"), 2.0);

    const auto record = read_run_record(options_.out);
    ASSERT_TRUE(record.has_value());
    EXPECT_EQ(record->stages.size(), 3U);
    EXPECT_EQ(record->sequence_name, "test_drive");
    EXPECT_EQ(record->config, options_.config);
    EXPECT_GE(record->stages.at("b").seconds, 0.0);
    EXPECT_EQ(record->stages.at("b").counts.at("frames"), 2.0);
}

// A stage's files skip the per-file fsync; the runner syncs them once before run.json calls the
// stage done, and run.json itself is written with its fsync.
TEST_F(RunnerTest, StageFilesAreSyncedOnceWhenTheStageEnds) {
    EXPECT_FALSE(io::sync_deferred());
    (void)run();
    EXPECT_TRUE(a_.sync_was_deferred);
    EXPECT_TRUE(c_.sync_was_deferred);
    EXPECT_FALSE(io::sync_deferred());
    b_.fail = true;
    EXPECT_THROW((void)run_pipeline(stages_,
                                    [&] {
                                        RunOptions o = options_;
                                        o.from = "b";
                                        return o;
                                    }()),
                 io::InputError);
    EXPECT_FALSE(io::sync_deferred());  // a failed stage ends the deferral too
}

TEST_F(RunnerTest, ConfigChangeRerunsThatStageAndDownstream) {
    (void)run();
    options_.config["b"]["k"] = 20;
    (void)run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 2, 2}));
    EXPECT_THAT(io::read_file_text(options_.out / "c.txt"), HasSubstr("20"));
}

TEST_F(RunnerTest, KilledRunResumesAfterTheLastFinishedStage) {
    b_.fail = true;
    EXPECT_THROW((void)run(), io::InputError);
    const auto record = read_run_record(options_.out);
    ASSERT_TRUE(record.has_value());
    EXPECT_EQ(record->stages.size(), 1U);  // only "a" finished
    EXPECT_TRUE(record->stages.contains("a"));
    b_.fail = false;
    (void)run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 2, 1}));
}

TEST_F(RunnerTest, MissingOutputIsRedone) {
    (void)run();
    std::filesystem::remove(options_.out / "b.txt");
    (void)run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 2, 1}));
}

TEST_F(RunnerTest, UntilStopsAndFromForces) {
    options_.until = "a";
    EXPECT_EQ(run().stages.size(), 1U);
    EXPECT_EQ(runs(), (std::vector<int>{1, 0, 0}));
    options_.until.reset();
    (void)run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 1, 1}));
    options_.from = "b";
    (void)run();
    EXPECT_EQ(runs(), (std::vector<int>{1, 2, 2}));
}

TEST_F(RunnerTest, FromReadsEarlierFilesOfAnotherTool) {
    options_.from = "b";
    // Nothing there: b's missing input is b's own clear error; a is never run.
    EXPECT_THROW((void)run(), io::InputError);
    EXPECT_EQ(runs(), (std::vector<int>{0, 1, 0}));
    // a's output written by another tool: b and c run on it, a still is not run.
    io::write_text_atomic(dir_ / "run" / "a.txt", "external");
    const RunReport report = run();
    EXPECT_EQ(runs(), (std::vector<int>{0, 2, 1}));
    ASSERT_EQ(report.stages.size(), 3U);
    EXPECT_TRUE(report.stages[0].external);
    EXPECT_FALSE(report.stages[1].external);
    EXPECT_THAT(io::read_file_text(dir_ / "run" / "c.txt"), HasSubstr("external"));
}

TEST_F(RunnerTest, UnknownStageIsAUsageError) {
    options_.until = "lfit";
    EXPECT_THAT([&] { (void)run(); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                          "--until: unknown stage 'lfit' (stages: a, b, c)"));
}

TEST_F(RunnerTest, RefusesARunFolderOfAnotherSequence) {
    (void)run();
    test::write_test_sequence(dir_ / "other", 3);
    options_.sequence = dir_ / "other";
    EXPECT_THAT([&] { (void)run(); }, ::testing::ThrowsMessage<io::InputError>(HasSubstr(
                                          "this run folder belongs to another sequence")));
}

}  // namespace
}  // namespace zopp::pipeline
