// SPDX-License-Identifier: MIT
// The command-line contract (docs/cli.md): exit 0 / 1 (one stderr line naming the
// file) / 2 (usage), tested on the real binary.
#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

using ::testing::HasSubstr;

using Result = zopp::test::CliResult;
using zopp::test::run_zopp;

int count_lines(const std::string& text) {
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(Cli, HelpAndVersion) {
    zopp::test::TempDir dir;
    const Result help = run_zopp(dir, "--help");
    EXPECT_EQ(help.status, 0);
    EXPECT_THAT(help.out, HasSubstr("info"));
    EXPECT_THAT(help.out, HasSubstr("Exit status"));
    EXPECT_EQ(run_zopp(dir, "info --help").status, 0);
    EXPECT_THAT(run_zopp(dir, "--version").out, HasSubstr("zopp 0."));
}

TEST(Cli, UsageErrorsExitTwo) {
    zopp::test::TempDir dir;
    EXPECT_EQ(run_zopp(dir, "").status, 2);
    EXPECT_EQ(run_zopp(dir, "no-such-command").status, 2);
    EXPECT_EQ(run_zopp(dir, "info").status, 2);  // SEQUENCE missing
    EXPECT_EQ(run_zopp(dir, "info a b").status, 2);
}

TEST(Cli, InfoOnAValidSequence) {
    zopp::test::TempDir dir;
    zopp::test::write_test_sequence(dir / "seq", 3);
    const Result result = run_zopp(dir, "info " + (dir / "seq").string());
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("frames    3 at 10 Hz"));
    EXPECT_THAT(result.out, HasSubstr("FRONT_LEFT     64x48 px"));
    EXPECT_THAT(result.out, HasSubstr("101 points per frame"));
    EXPECT_EQ(result.err, "");  // no progress bar when stderr is not a terminal
}

// Each kind of bad input: exit 1, exactly one line on stderr, naming the file and the problem.
void expect_bad_input(const std::function<void(const std::filesystem::path&)>& mutate,
                      const std::string& file,
                      const std::string& problem) {
    zopp::test::TempDir dir;
    zopp::test::write_test_sequence(dir / "seq", 3);
    mutate(dir / "seq");
    const Result result = run_zopp(dir, "info " + (dir / "seq").string());
    EXPECT_EQ(result.status, 1);
    EXPECT_EQ(count_lines(result.err), 1) << result.err;
    EXPECT_THAT(result.err,
                HasSubstr("zopp: error: " + (dir / "seq" / file).string() + ": " + problem));
    EXPECT_EQ(result.out, "");
}

TEST(Cli, BadInputExitsOneWithOneLine) {
    expect_bad_input(
        [](const auto& seq) {
            zopp::io::write_text_atomic(seq / "sequence.json", "{\"format\": ");
        },
        "sequence.json", "not valid JSON");
    expect_bad_input([](const auto& seq) { std::filesystem::remove(seq / "sequence.json"); },
                     "sequence.json", "file not found");
    expect_bad_input(
        [](const auto& seq) {
            const auto path = zopp::io::lidar_file(seq, 2, "TOP");
            auto bytes = zopp::io::read_file_bytes(path);
            bytes.pop_back();
            zopp::io::write_file_atomic(path, bytes);
        },
        "frames/000002/lidar_TOP.bin",
        "size 1631 bytes is not a multiple of the 16-byte point record");
    expect_bad_input(
        [](const auto& seq) {
            std::string text = zopp::io::read_file_text(seq / "poses.json");
            text.replace(text.find("1.0"), 3, "2.0");  // first rotation entry of frame 0
            zopp::io::write_text_atomic(seq / "poses.json", text);
        },
        "poses.json", "frames[0].T_world_vehicle: not a rigid transform");
    expect_bad_input(
        [](const auto& seq) {
            const zopp::core::Image8 small{10, 10, 3, std::vector<std::uint8_t>(300, 0)};
            zopp::io::write_image8(zopp::io::frame_folder(seq, 1) / "FRONT.png", small);
        },
        "frames/000001/FRONT.png", "image is 10x10, sequence.json says FRONT is 64x48");
}

TEST(Cli, FirstBadFrameIsReportedWhateverTheThreads) {
    zopp::test::TempDir dir;
    zopp::test::write_test_sequence(dir / "seq", 8);
    for (const std::size_t frame : {6U, 3U}) {
        std::filesystem::remove(zopp::io::lidar_file(dir / "seq", frame, "TOP"));
    }
    for (const char* threads : {"1", "2", "0"}) {
        const Result result =
            run_zopp(dir, "info " + (dir / "seq").string() + " --threads " + threads);
        EXPECT_EQ(result.status, 1);
        EXPECT_THAT(result.err, HasSubstr("frames/000003/lidar_TOP.bin: file not found"));
    }
    EXPECT_EQ(run_zopp(dir, "--threads -3 info " + (dir / "seq").string()).status, 2);
}

}  // namespace
