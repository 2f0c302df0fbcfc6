// SPDX-License-Identifier: MIT
// zopp batch on the real binary (issue 21): four short synthetic sequences, one corrupt, with
// names a shell would misread. The local executor finishes the three good ones and fails the
// bad one with its error line; pooled metrics equal one zopp eval over the joined sequences;
// kill -9 of the driver then --resume redoes nothing finished; and on a real one-node Slurm
// (started here from slurm-wlm and munge, skipped where it cannot start) an array task frozen
// inside a stage and killed there with scancel is resumed, and the outputs are byte-identical to
// the local executor's; a full disk under one sequence fails only that one, and --resume
// finishes it.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <signal.h>
#include <string>
#include <sys/stat.h>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "concatenate.hpp"
#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/batch/job_status.hpp"
#include "zopp/batch/process.hpp"
#include "zopp/batch/shell_quote.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/pipeline/run_record.hpp"
#include "zopp/pipeline/stages.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using zopp::batch::JobState;
using zopp::batch::read_job_status;
using zopp::batch::shell_quote;
using zopp::test::run_zopp;
using Json = nlohmann::json;

// Names a shell would run or split if the sbatch script did not quote them.
const std::vector<std::string> kNames = {"s 1", "it's \"two\"", "$(touch PWNED)",
                                         "bad `touch PWNED2`"};
constexpr std::size_t kBad = 3;

std::string q(const fs::path& path) {
    return shell_quote(path.string());
}

bool wait_for(const std::function<bool()>& condition, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (condition()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return condition();
}

// Every file under a run folder but run.json (timings, thread count), with its bytes.
std::map<std::string, std::string> run_files(const fs::path& run) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(run)) {
        if (!entry.is_regular_file() || entry.path().filename() == "run.json") continue;
        files[fs::relative(entry.path(), run).string()] = zopp::io::read_file_text(entry.path());
    }
    return files;
}

// The files that differ between two run folders (run.json aside), or are only in one.
std::vector<std::string> differing_files(const fs::path& a, const fs::path& b) {
    const auto files_a = run_files(a), files_b = run_files(b);
    std::vector<std::string> differ;
    for (const auto& [name, bytes] : files_a) {
        const auto other = files_b.find(name);
        if (other == files_b.end() || other->second != bytes) differ.push_back(name);
    }
    for (const auto& [name, bytes] : files_b)
        if (!files_a.contains(name)) differ.push_back(name + " (only in the second)");
    return differ;
}

bool any_pwned(const fs::path& dir) {
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.path().filename().string().rfind("PWNED", 0) == 0) return true;
    return fs::exists("PWNED") || fs::exists("PWNED2");
}

class BatchCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new zopp::test::TempDir();
        const fs::path scenario = *dir_ / "tiny.yaml";
        // Few rays and pixels, a coarse grid: each sequence runs in seconds.
        zopp::io::write_text_atomic(scenario,
                                    "name: tiny\nlidar: {beams: 16, azimuth_steps: 600}\n"
                                    "cameras: {width_px: 96, height_px: 60}\n"
                                    "occupancy: {voxel_m: 1.6}\n");
        Json sequences = Json::array();
        for (std::size_t i = 0; i < kNames.size(); ++i) {
            const fs::path seq = *dir_ / ("seq" + std::to_string(i));
            const auto synth =
                run_zopp(*dir_, "synth --out " + q(seq) + " --frames 2 --seed " +
                                    std::to_string(i + 1) + " --scenario " + q(scenario));
            ASSERT_EQ(synth.status, 0) << synth.err;
            sequences.push_back({{"path", seq.string()}, {"name", kNames[i]}});
        }
        // The corrupt one: a LiDAR file cut mid-record.
        const fs::path lidar = *dir_ / "seq3" / "frames" / "000001" / "lidar_TOP.bin";
        fs::resize_file(lidar, fs::file_size(lidar) - 3);
        zopp::io::write_text_atomic(manifest(),
                                    Json{{"format", "zopp-batch/1"},
                                         // the tiny world's occupancy truth has 1.6 m voxels
                                         {"set", {"occupancy.voxel_m=1.6"}},
                                         {"sequences", sequences}}
                                        .dump(2));
        const auto local = run_zopp(
            *dir_, "batch " + q(manifest()) + " --out " + q(local_out()) + " --jobs 2 --threads 1");
        local_status_ = local.status;
        local_err_ = local.err + local.out;
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static fs::path manifest() { return *dir_ / "manifest.json"; }
    static fs::path local_out() { return *dir_ / "local"; }
    static zopp::test::TempDir* dir_;
    static int local_status_;
    static std::string local_err_;
};
zopp::test::TempDir* BatchCli::dir_ = nullptr;
int BatchCli::local_status_ = -1;
std::string BatchCli::local_err_;

TEST_F(BatchCli, LocalFinishesTheGoodAndFailsTheBadWithItsErrorLine) {
    EXPECT_EQ(local_status_, 1) << local_err_;  // one sequence failed
    EXPECT_THAT(local_err_, HasSubstr("1 of 4 sequences failed"));
    const Json status = Json::parse(zopp::io::read_file_text(local_out() / "status.json"));
    EXPECT_EQ(status["counts"]["done"], 3);
    EXPECT_EQ(status["counts"]["failed"], 1);
    for (std::size_t i = 0; i < kNames.size(); ++i) {
        const Json& s = status["sequences"][kNames[i]];
        if (i == kBad) {
            EXPECT_EQ(s["state"], "failed");
            EXPECT_THAT(s["error"].get<std::string>(), HasSubstr("lidar_TOP.bin"));
            EXPECT_FALSE(s["stage"].get<std::string>().empty());  // where it failed
        } else {
            EXPECT_EQ(s["state"], "done") << kNames[i] << ": " << s["error"];
            EXPECT_EQ(s["frames"], 2);
            EXPECT_GT(s["peak_rss_bytes"].get<double>(), 1e6);
            EXPECT_TRUE(s["stage_seconds"].contains("occupancy"));
            EXPECT_TRUE(fs::exists(local_out() / "runs" / kNames[i] / "boxes.json"));
        }
    }
    const auto table = run_zopp(*dir_, "batch --status --out " + q(local_out()));
    EXPECT_EQ(table.status, 0) << table.err;
    EXPECT_THAT(table.out, HasSubstr("3 done, 1 failed"));
    EXPECT_FALSE(any_pwned(dir_->path()));
}

TEST_F(BatchCli, PooledMetricsEqualOneEvalOfTheJoinedSequences) {
    const fs::path pooled = *dir_ / "pooled.json";
    const auto eval = run_zopp(*dir_, "eval --gt-manifest " + q(manifest()) + " --pred " +
                                          q(local_out()) + " --json " + q(pooled));
    ASSERT_EQ(eval.status, 0) << eval.err;
    EXPECT_THAT(eval.err, HasSubstr("left out " + kNames[kBad] + ": its job failed"));
    EXPECT_THAT(eval.out, HasSubstr("Pooled over 3 sequences (6 frames)"));
    EXPECT_THAT(eval.out, HasSubstr("Worst 3 by mean L2 APH"));
    std::vector<fs::path> sequences, runs;
    for (std::size_t i = 0; i < kBad; ++i) {
        sequences.push_back(*dir_ / ("seq" + std::to_string(i)));
        runs.push_back(local_out() / "runs" / kNames[i]);
    }
    const fs::path joined = *dir_ / "joined", joined_run = *dir_ / "joined_run";
    zopp::test::concatenate_sequences(sequences, runs, joined, joined_run);
    const fs::path single = *dir_ / "single.json";
    const auto one = run_zopp(*dir_, "eval --gt " + q(joined) + " --pred " + q(joined_run) +
                                         " --tasks det,track,seg,occ --json " + q(single));
    ASSERT_EQ(one.status, 0) << one.err;
    const Json a = Json::parse(zopp::io::read_file_text(pooled));
    const Json b = Json::parse(zopp::io::read_file_text(single));
    for (const char* key :
         {"det", "det_camera", "track", "track_camera", "seg", "seg_camera", "occ"}) {
        ASSERT_TRUE(b.contains(key)) << key;
        EXPECT_EQ(a[key], b[key]) << key;
    }
    EXPECT_EQ(a["frames"], 6);
    EXPECT_EQ(a["sequences"].size(), 3u);
    // A mean of per-sequence numbers is not what was computed (the sequences differ).
    EXPECT_TRUE(a["sequences"][kNames[0]]["det"] != a["sequences"][kNames[1]]["det"]);
}

TEST_F(BatchCli, KillingTheDriverThenResumeRedoesNothingFinished) {
    const fs::path out = *dir_ / "killed";
    const int driver = zopp::batch::spawn_logged(
        {ZOPP_EXE, "batch", manifest().string(), "--out", out.string(), "--jobs", "1"},
        *dir_ / "killed.log");
    // Kill it once the first sequence is done and the second is running.
    const bool reached = wait_for(
        [&] {
            return read_job_status(out, kNames[0]).state == JobState::done &&
                   read_job_status(out, kNames[1]).state == JobState::running;
        },
        300);
    kill(driver, SIGKILL);
    while (!zopp::batch::poll_child(driver))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(reached) << zopp::io::read_file_text(*dir_ / "killed.log");
    const auto first_mtime = fs::last_write_time(out / "runs" / kNames[0] / "boxes.json");
    const auto resumed = run_zopp(*dir_, "batch --resume --out " + q(out) + " --jobs 1");
    EXPECT_EQ(resumed.status, 1) << resumed.err;  // the bad one fails again
    for (std::size_t i = 0; i < kBad; ++i) {
        const auto s = read_job_status(out, kNames[i]);
        EXPECT_EQ(s.state, JobState::done) << kNames[i] << ": " << s.error;
    }
    // The finished one was not rerun; the one running at the kill was waited for, not restarted.
    EXPECT_EQ(read_job_status(out, kNames[0]).attempts, 1);
    EXPECT_EQ(read_job_status(out, kNames[1]).attempts, 1);
    EXPECT_EQ(fs::last_write_time(out / "runs" / kNames[0] / "boxes.json"), first_mtime);
    for (std::size_t i = 0; i < kBad; ++i)
        EXPECT_THAT(differing_files(out / "runs" / kNames[i], local_out() / "runs" / kNames[i]),
                    ::testing::IsEmpty())
            << kNames[i];
}

TEST_F(BatchCli, MemoryLimitSerialisesJobsAndRefusesWhatCannotFit) {
    // Two jobs of 100 MiB (the estimate before any is measured; after, 1.25 x the ~80 MiB
    // measured) never fit together under 150 MiB: one at a time, although --jobs 2.
    const fs::path out = *dir_ / "memory";
    const auto run = run_zopp(*dir_, "batch " + q(manifest()) + " --out " + q(out) +
                                         " --jobs 2 --max-memory 150M --job-memory 100M");
    EXPECT_EQ(run.status, 1) << run.err;  // the bad one
    std::vector<std::pair<double, double>> spans;
    for (std::size_t i = 0; i < kBad; ++i) {
        const auto s = read_job_status(out, kNames[i]);
        ASSERT_EQ(s.state, JobState::done) << kNames[i] << ": " << s.error;
        spans.emplace_back(s.started_unix_s, s.finished_unix_s);
    }
    std::sort(spans.begin(), spans.end());
    for (std::size_t i = 1; i < spans.size(); ++i)
        EXPECT_LE(spans[i - 1].second, spans[i].first);
    // Alone above the limit: not started, and the record says so with both numbers.
    const fs::path small = *dir_ / "small";
    const auto refused = run_zopp(*dir_, "batch " + q(manifest()) + " --out " + q(small) +
                                             " --max-memory 50M --job-memory 100M");
    EXPECT_EQ(refused.status, 1);
    const auto s = read_job_status(small, kNames[0]);
    EXPECT_EQ(s.state, JobState::failed);
    EXPECT_THAT(s.error, HasSubstr("not started: its estimated peak memory 100 MiB exceeds "
                                   "--max-memory 50 MiB"));
    EXPECT_EQ(s.attempts, 0);
}

TEST_F(BatchCli, AFullDiskFailsOnlyItsSequenceAndResumeFinishesIt) {
    const fs::path out = *dir_ / "full";
    // The disk under one sequence's run folder is full (tests/support/fault_inject.cpp).
    const std::string victim = kNames[1];
    setenv("LD_PRELOAD", ZOPP_FAULT_INJECT, 1);
    setenv("ZOPP_FAULT_FULL", (out / "runs" / victim).c_str(), 1);
    const auto run =
        run_zopp(*dir_, "batch " + q(manifest()) + " --out " + q(out) + " --jobs 2 --threads 1");
    unsetenv("ZOPP_FAULT_FULL");
    unsetenv("LD_PRELOAD");
    EXPECT_EQ(run.status, 1) << run.err;
    const auto full = read_job_status(out, victim);
    EXPECT_EQ(full.state, JobState::failed);
    EXPECT_THAT(full.error, HasSubstr("No space left on device"));
    for (std::size_t i = 0; i < kBad; ++i) {
        if (kNames[i] == victim) continue;
        EXPECT_EQ(read_job_status(out, kNames[i]).state, JobState::done) << kNames[i];
    }
    // Space again: --resume finishes it, touches nothing else, and its files are a clean run's.
    const auto resumed = run_zopp(*dir_, "batch --resume --out " + q(out) + " --jobs 2");
    EXPECT_EQ(resumed.status, 1) << resumed.err;  // the bad one fails again
    for (std::size_t i = 0; i < kBad; ++i) {
        const auto s = read_job_status(out, kNames[i]);
        EXPECT_EQ(s.state, JobState::done) << kNames[i] << ": " << s.error;
        EXPECT_EQ(s.attempts, kNames[i] == victim ? 2 : 1) << kNames[i];
        EXPECT_THAT(differing_files(out / "runs" / kNames[i], local_out() / "runs" / kNames[i]),
                    ::testing::IsEmpty())
            << kNames[i];
    }
}

// Whether a process exists and is not a zombie (one whose parent died first may stay a zombie
// where the container's init does not reap).
bool process_alive(int pid) {
    if (kill(pid, 0) != 0) return false;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const auto paren = line.rfind(')');
    return paren == std::string::npos || paren + 2 >= line.size() || line[paren + 2] != 'Z';
}

// Whether a run folder's run.json calls a stage done.
bool stage_done(const fs::path& run, const std::string& stage) {
    const auto record = zopp::pipeline::read_run_record(run);
    return record && record->stages.contains(stage);
}

// A job's process stopped (SIGSTOP) inside a stage its run.json does not call done.
struct Frozen {
    std::string name;
    std::string stage;
    int pid = 0;
};

// The pipeline's stages in order (what run.json names).
std::vector<std::string> stage_names() {
    std::vector<std::string> names;
    for (const auto& stage : zopp::pipeline::make_stages())
        names.emplace_back(stage->name());
    return names;
}

// Whether at least two whole stages come after this one. Slurm resumes a stopped task (SIGCONT)
// a moment before its SIGTERM, and on a loaded machine that moment has been seen to finish the
// stage the task was stopped in: two whole stages after it cannot also finish in it.
bool two_stages_follow(const std::string& stage) {
    const std::vector<std::string> names = stage_names();
    const auto it = std::find(names.begin(), names.end(), stage);
    return it != names.end() && names.end() - it > 2;
}

// Stops the job's process if it is running a stage not yet done with two stages after it, and
// checks again once stopped (the stage could have ended between the reads and the signal); else
// lets it go on.
std::optional<Frozen> freeze_mid_run(const fs::path& out, const std::string& name) {
    const auto s = read_job_status(out, name);
    const fs::path run = out / "runs" / name;
    if (s.state != JobState::running || !two_stages_follow(s.stage) || s.pid <= 0 ||
        stage_done(run, s.stage))
        return std::nullopt;
    if (kill(s.pid, SIGSTOP) != 0) return std::nullopt;
    const auto again = read_job_status(out, name);
    if (again.state == JobState::running && again.pid == s.pid && two_stages_follow(again.stage) &&
        !stage_done(run, again.stage))
        return Frozen{name, again.stage, s.pid};
    kill(s.pid, SIGCONT);
    return std::nullopt;
}

// A one-node Slurm cluster on localhost for the test's life (tests/batch/slurm_cluster.sh).
class SlurmCluster {
  public:
    explicit SlurmCluster(const fs::path& dir) : dir_(dir) {
        const std::string script = std::string(ZOPP_SOURCE_DIR) + "/tests/batch/slurm_cluster.sh";
        const auto r = zopp::batch::run_command({"bash", script, "start", dir.string()});
        started_ = r.exit_status == 0;
        why_ = r.err;
        if (started_) setenv("SLURM_CONF", (dir / "slurm.conf").c_str(), 1);
    }
    ~SlurmCluster() {
        const std::string script = std::string(ZOPP_SOURCE_DIR) + "/tests/batch/slurm_cluster.sh";
        (void)zopp::batch::run_command({"bash", script, "stop", dir_.string()});
        unsetenv("SLURM_CONF");
    }
    [[nodiscard]] bool started() const { return started_; }
    [[nodiscard]] const std::string& why() const { return why_; }

  private:
    fs::path dir_;
    bool started_ = false;
    std::string why_;
};

TEST_F(BatchCli, SlurmArrayWithAKilledTaskResumesToTheLocalBytes) {
    SlurmCluster cluster(*dir_ / "cluster");
    if (!cluster.started()) {
        // CI sets ZOPP_REQUIRE_SLURM (.ci/run): there the test must run, not skip.
        if (std::getenv("ZOPP_REQUIRE_SLURM") != nullptr)
            FAIL() << "ZOPP_REQUIRE_SLURM is set but no local Slurm started: " << cluster.why();
        GTEST_SKIP() << "no local Slurm: " << cluster.why();
    }
    // A folder name a shell would misread, written into the sbatch script.
    const fs::path out = *dir_ / "slurm out $(touch PWNED) 'q'";
    const std::vector<std::string> slurm = {"--executor", "slurm", "--cpus-per-task", "1",
                                            "--mem",      "300M",  "--time",          "10",
                                            "--poll",     "0.3"};
    std::vector<std::string> argv = {ZOPP_EXE, "batch", manifest().string(), "--out", out.string()};
    argv.insert(argv.end(), slurm.begin(), slurm.end());
    const int driver = zopp::batch::spawn_logged(argv, *dir_ / "slurm.log");
    // Freeze a good sequence's task inside a stage (SIGSTOP), then scancel it: the kill lands
    // mid-run whatever the machine's load (a 2-frame task could otherwise finish first).
    std::optional<Frozen> frozen;
    wait_for(
        [&] {
            for (std::size_t i = 0; i < kBad && !frozen; ++i)
                frozen = freeze_mid_run(out, kNames[i]);
            return frozen.has_value();
        },
        300);
    if (!frozen) kill(driver, SIGKILL);
    ASSERT_TRUE(frozen) << "no task of a good sequence was caught inside a stage in 300 s:\n"
                        << zopp::io::read_file_text(*dir_ / "slurm.log");
    std::cerr << "froze " << frozen->name << " (pid " << frozen->pid << ") in its " << frozen->stage
              << " stage; scancel\n";
    std::string id = zopp::io::read_file_text(out / "slurm" / "last_job_id");
    id.erase(id.find_last_not_of('\n') + 1);
    const auto task = std::to_string(static_cast<std::size_t>(
        std::find(kNames.begin(), kNames.end(), frozen->name) - kNames.begin()));
    const auto scancel = zopp::batch::run_command({"scancel", id + "_" + task});
    EXPECT_EQ(scancel.exit_status, 0) << scancel.err;
    // Slurm sends SIGCONT, SIGTERM, then SIGKILL after KillWait (2 s): the task must be gone.
    const bool gone = wait_for([&] { return !process_alive(frozen->pid); }, 60);
    if (!gone) kill(frozen->pid, SIGKILL);
    EXPECT_TRUE(gone) << "scancel left the frozen task's process " << frozen->pid << " alive";
    const bool ended = wait_for([&] { return zopp::batch::poll_child(driver).has_value(); }, 600);
    if (!ended) kill(driver, SIGKILL);
    ASSERT_TRUE(ended) << zopp::io::read_file_text(*dir_ / "slurm.log");
    // It was cancelled mid-run: failed with Slurm's word, and its run not finished (the last
    // stage not done; the one it was stopped in may have ended in Slurm's SIGCONT-SIGTERM gap).
    const std::string& cancelled = frozen->name;
    const auto killed = read_job_status(out, cancelled);
    EXPECT_EQ(killed.state, JobState::failed);
    EXPECT_THAT(killed.error, HasSubstr("CANCELLED"));
    EXPECT_FALSE(stage_done(out / "runs" / cancelled, stage_names().back()))
        << cancelled << ": stopped in its " << frozen->stage
        << " stage and cancelled, yet run.json calls its last stage done";
    std::cerr << cancelled << " after the cancel: " << frozen->stage
              << (stage_done(out / "runs" / cancelled, frozen->stage) ? " done" : " not done")
              << "\n";

    std::string resume = "batch --resume --out " + q(out);
    for (const std::string& arg : slurm)
        resume += " " + arg;
    const auto resumed = run_zopp(*dir_, resume);
    EXPECT_EQ(resumed.status, 1) << resumed.err;  // the bad one fails again
    for (std::size_t i = 0; i < kNames.size(); ++i) {
        const auto s = read_job_status(out, kNames[i]);
        if (i == kBad) {
            EXPECT_EQ(s.state, JobState::failed);
            EXPECT_THAT(s.error, HasSubstr("lidar_TOP.bin"));
            continue;
        }
        EXPECT_EQ(s.state, JobState::done) << kNames[i] << ": " << s.error;
        EXPECT_EQ(s.attempts, kNames[i] == cancelled ? 2 : 1) << kNames[i];
        EXPECT_THAT(differing_files(out / "runs" / kNames[i], local_out() / "runs" / kNames[i]),
                    ::testing::IsEmpty())
            << kNames[i] << (kNames[i] == cancelled ? " (the cancelled one)" : "");
    }
    EXPECT_FALSE(any_pwned(dir_->path()));
}

}  // namespace
