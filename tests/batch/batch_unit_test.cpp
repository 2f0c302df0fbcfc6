// SPDX-License-Identifier: MIT
// The pure parts of zopp batch: shell quoting (checked through a real bash), the sbatch script,
// the memory model, sizes, the progress line and its ETA, status.json, and the manifest's errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/batch/executors.hpp"
#include "zopp/batch/manifest.hpp"
#include "zopp/batch/memory_model.hpp"
#include "zopp/batch/process.hpp"
#include "zopp/batch/shell_quote.hpp"
#include "zopp/batch/status.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace zopp::batch;

const std::vector<std::string> kNasty = {"plain",      "two words", "it's",       "\"dq\"",
                                         "$(touch X)", "`id`",      "a\\b",       "$HOME",
                                         "'",          "''",        "; rm -rf /", "*"};

TEST(ShellQuote, BashReadsBackExactlyTheText) {
    for (const std::string& text : kNasty) {
        const CommandResult r = run_command({"bash", "-c", "printf %s " + shell_quote(text)});
        EXPECT_EQ(r.exit_status, 0);
        EXPECT_EQ(r.out, text);
    }
    EXPECT_EQ(slurm_filename_escape("a%b%%"), "a%%b%%%%");
}

TEST(SbatchScript, NamesAndPathsAreDataForTheShell) {
    SlurmOptions options;
    options.partition = "gpu";
    options.gres = "gpu:1";
    const std::string script = sbatch_script(kNasty, "/o $(x) 'q'", "/bin/z z", options);
    EXPECT_THAT(script, HasSubstr("#SBATCH --cpus-per-task=4\n"));
    EXPECT_THAT(script, HasSubstr("#SBATCH --gres=gpu:1\n"));
    EXPECT_THAT(script, HasSubstr("#SBATCH --partition=gpu\n"));
    // Run the script's head (up to the exec) in bash and print what it assigned.
    const std::string head = script.substr(0, script.find("exec "));
    for (std::size_t i = 0; i < kNasty.size(); ++i) {
        const CommandResult r =
            run_command({"bash", "-c",
                         "SLURM_ARRAY_TASK_ID=" + std::to_string(i) + "\nmkdir() { :; }\n" + head +
                             "printf '%s|%s|%s' \"$zopp\" \"$out\" \"$name\""});
        EXPECT_EQ(r.out, "/bin/z z|/o $(x) 'q'|" + kNasty[i]) << r.err;
    }
    options.partition = "gpu;rm";
    EXPECT_THROW((void)sbatch_script(kNasty, "/o", "/z", options), std::invalid_argument);
}

TEST(MemoryModel, FitsPeakAgainstFramesAndKeepsAMargin) {
    EXPECT_EQ(estimate_job_bytes(fit_memory_model({}), 100, 777), 777u);  // nothing measured
    const std::vector<MemorySample> flat = {{50, 1000}, {50, 1200}};
    const MemoryModel one = fit_memory_model(flat);
    EXPECT_EQ(one.per_frame_bytes, 0.0);                 // one length: no slope
    EXPECT_EQ(estimate_job_bytes(one, 1000, 0), 1500u);  // 1.25 x the largest
    const std::vector<MemorySample> linear = {{100, 2000}, {200, 3000}, {300, 4000}};
    const MemoryModel m = fit_memory_model(linear);
    EXPECT_NEAR(m.per_frame_bytes, 10.0, 1e-9);
    EXPECT_NEAR(m.base_bytes, 1000.0, 1e-6);
    EXPECT_EQ(estimate_job_bytes(m, 400, 0), 6250u);
    EXPECT_EQ(estimate_job_bytes(m, 0, 0), 4000u);  // never below a peak seen
    const std::vector<MemorySample> shrinking = {{100, 3000}, {200, 2000}};
    EXPECT_EQ(fit_memory_model(shrinking).per_frame_bytes, 0.0);
}

TEST(Progress, BarCountsAndEtaAtThisSessionsPace) {
    const StateCounts c{.pending = 10, .running = 2, .done = 6, .failed = 2};
    // 8 finished, 3 of them before this session: 5 in 100 s, 12 left -> 240 s.
    EXPECT_DOUBLE_EQ(eta_seconds(c, 3, 100.0), 240.0);
    EXPECT_EQ(eta_seconds(c, 8, 100.0), -1.0);  // none finished yet this session: unknown
    EXPECT_EQ(progress_line(c, 20, 240.0),
              "batch [#########...............] 8/20  done 6  failed 2  running 2  ETA 4m00s");
    EXPECT_THAT(progress_line(c, 20, -1.0), HasSubstr("ETA ?"));
    EXPECT_THAT(progress_line(c, 20, 3725.0), HasSubstr("ETA 1h02m"));
    EXPECT_THAT(progress_line(StateCounts{.done = 4}, 4, 0.0),
                HasSubstr("[########################] 4/4"));
}

TEST(BatchStatus, JsonHoldsEveryFieldOfEachSequenceAndTheCounts) {
    const zopp::test::TempDir dir;
    JobStatus failed;
    failed.state = JobState::failed;
    failed.stage = "lift";
    failed.attempts = 2;
    failed.host = "node7";
    failed.started_unix_s = 100.0;
    failed.finished_unix_s = 130.5;
    failed.seconds = 30.5;
    failed.stage_seconds = {{"vision", 12.0}, {"associate", 3.0}};
    failed.stage_peak_rss_bytes = {{"vision", 80u << 20}, {"associate", 90u << 20}};
    failed.peak_rss_bytes = 95u << 20;
    failed.frames = 200;
    failed.error = "frames/000001/lidar_TOP.bin: truncated";
    const std::vector<NamedStatus> statuses = {{"a", failed}, {"b", JobStatus{}}};
    write_batch_status(dir.path(), statuses);
    const auto json = nlohmann::json::parse(zopp::io::read_file_text(dir.path() / "status.json"));
    EXPECT_EQ(json["format"], "zopp-batch-status/1");
    EXPECT_EQ(json["counts"],
              (nlohmann::json{{"pending", 1}, {"running", 0}, {"done", 0}, {"failed", 1}}));
    const nlohmann::json& a = json["sequences"]["a"];
    EXPECT_EQ(a["state"], "failed");
    EXPECT_EQ(a["stage"], "lift");
    EXPECT_EQ(a["attempts"], 2);
    EXPECT_EQ(a["host"], "node7");
    EXPECT_EQ(a["started_unix_s"], 100.0);
    EXPECT_EQ(a["finished_unix_s"], 130.5);
    EXPECT_EQ(a["seconds"], 30.5);
    EXPECT_EQ(a["stage_seconds"]["vision"], 12.0);
    EXPECT_EQ(a["stage_peak_rss_bytes"]["associate"], 90u << 20);
    EXPECT_EQ(a["peak_rss_bytes"], 95u << 20);
    EXPECT_EQ(a["frames"], 200);
    EXPECT_EQ(a["error"], failed.error);
    EXPECT_EQ(json["sequences"]["b"]["state"], "pending");
    const std::string table = format_status_table(statuses);
    EXPECT_THAT(table, HasSubstr("lift"));
    EXPECT_THAT(table, HasSubstr("2 sequences: 0 done, 1 failed, 0 running, 1 pending"));
}

TEST(MemorySize, ReadsBinaryUnitsAndRefusesTheRest) {
    EXPECT_EQ(parse_memory_size("16G", "--x"), 16ull << 30);
    EXPECT_EQ(parse_memory_size("512M", "--x"), 512ull << 20);
    EXPECT_EQ(parse_memory_size("1.5K", "--x"), 1536u);
    EXPECT_EQ(parse_memory_size("4096", "--x"), 4096u);
    for (const char* bad : {"", "G", "-1G", "3X", "1GB", "nan"})
        EXPECT_THROW((void)parse_memory_size(bad, "--x"), std::invalid_argument) << bad;
}

TEST(Manifest, ReadsEntriesAndNamesEveryProblem) {
    zopp::test::TempDir dir;
    fs::create_directories(dir / "seqs" / "a");
    fs::create_directories(dir / "raw");
    zopp::io::write_text_atomic(dir / "raw" / "x.tfrecord", "");
    zopp::io::write_text_atomic(dir / "raw" / "y.tfrecord", "");
    zopp::io::write_text_atomic(dir / "raw" / "notes.txt", "");
    zopp::io::write_text_atomic(dir / "m.yaml",
                                "format: zopp-batch/1\nset: [lift.parallax_filter=false]\n"
                                "sequences:\n  - seqs/a\n  - {path: seqs/a, name: again}\n"
                                "  - {convert: {from: waymo, folder: raw, suffix: .tfrecord}}\n");
    const Manifest m = read_manifest(dir / "m.yaml");
    ASSERT_EQ(m.jobs.size(), 4u);
    EXPECT_EQ(m.jobs[0].name, "a");
    EXPECT_EQ(m.jobs[0].sequence, dir.path() / "seqs" / "a");
    EXPECT_EQ(m.jobs[1].name, "again");
    EXPECT_EQ(m.jobs[2].name, "x");
    EXPECT_EQ(m.jobs[3].convert->input, dir.path() / "raw" / "y.tfrecord");
    EXPECT_EQ(job_sequence(m.jobs[3], "/o"), fs::path("/o/sequences/y"));
    EXPECT_EQ(m.overrides, std::vector<std::string>{"lift.parallax_filter=false"});
    const auto problem = [&](const std::string& body) {
        zopp::io::write_text_atomic(dir / "bad.yaml", "format: zopp-batch/1\n" + body);
        try {
            (void)read_manifest(dir / "bad.yaml");
        } catch (const zopp::io::InputError& error) {
            return std::string(error.what());
        }
        return std::string("no error");
    };
    EXPECT_THAT(problem("sequences: [seqs/a, seqs/a]"), HasSubstr("'a' is used twice"));
    EXPECT_THAT(problem("sequences: [{path: seqs/a, nmae: b}]"), HasSubstr("unknown key 'nmae'"));
    EXPECT_THAT(problem("sequences: [{path: seqs/a, name: 'x/y'}]"), HasSubstr("contains '/'"));
    // A job name becomes the folder runs/<name>: it must not climb out of the batch folder.
    EXPECT_THAT(problem("sequences: [{path: seqs/a, name: '../evil'}]"), HasSubstr("contains '/'"));
    EXPECT_THAT(problem("sequences: [{path: seqs/a, name: '..'}]"),
                HasSubstr("is not a file name"));
    EXPECT_THAT(problem("sequences: [{convert: {from: kitti, input: raw}}]"), HasSubstr("kitti"));
    EXPECT_THAT(problem("sequences: [{convert: {from: waymo, input: nope}}]"),
                HasSubstr("no such file"));
    EXPECT_THAT(problem("sequences: []"), HasSubstr("no sequences"));
    EXPECT_THAT(problem("sequences: [seqs/a]\nextra: 1"), HasSubstr("unknown key 'extra'"));
}

}  // namespace
