// SPDX-License-Identifier: MIT
// The precheck of zopp run (io::precheck_sequence): every sensor file of every frame, cheaply
// (sizes and image headers), with the reader's own messages, lowest frame first.
#include "zopp/io/sequence_check.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"

namespace zopp {
namespace {

using ::testing::HasSubstr;

std::string precheck_error(const std::filesystem::path& sequence) {
    try {
        (void)io::precheck_sequence(io::SequenceReader(sequence));
    } catch (const io::InputError& error) {
        return error.what();
    }
    return "no error";
}

TEST(Precheck, CountsEveryFileOfAValidSequence) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 4);
    const io::PrecheckReport report = io::precheck_sequence(io::SequenceReader(dir / "seq"));
    EXPECT_EQ(report.lidar_files, 4U);
    EXPECT_EQ(report.image_files, 8U);
}

TEST(Precheck, AnImageOfAnotherSizeFromItsHeader) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 3);
    const std::filesystem::path image = io::frame_folder(dir / "seq", 2) / "FRONT.png";
    io::write_image8(image, {32, 24, 3, std::vector<std::uint8_t>(32 * 24 * 3, 1)});
    // The message the reader gives when it decodes the image.
    const std::string expected =
        image.string() + ": image is 32x24, sequence.json says FRONT is 64x48";
    EXPECT_EQ(precheck_error(dir / "seq"), expected);
    try {
        (void)io::SequenceReader(dir / "seq").read_image(2, 0);
        ADD_FAILURE() << "the reader accepted it";
    } catch (const io::InputError& error) {
        EXPECT_EQ(std::string(error.what()), expected);
    }
}

TEST(Precheck, TheLowestBadFrameIsNamed) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 5);
    std::filesystem::remove(io::lidar_file(dir / "seq", 4, "TOP"));
    std::filesystem::resize_file(io::lidar_file(dir / "seq", 2, "TOP"), 17);
    EXPECT_THAT(precheck_error(dir / "seq"),
                HasSubstr("frames/000002/lidar_TOP.bin: size 17 bytes is not a multiple"));
}

TEST(Precheck, MissingAndUndecodableImages) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 2);
    io::write_text_atomic(io::frame_folder(dir / "seq", 0) / "FRONT_LEFT.png", "text");
    EXPECT_THAT(precheck_error(dir / "seq"), HasSubstr("FRONT_LEFT.png: neither a PNG nor a JPEG"));
    std::filesystem::remove(io::frame_folder(dir / "seq", 0) / "FRONT_LEFT.png");
    EXPECT_THAT(precheck_error(dir / "seq"), HasSubstr("FRONT_LEFT.png: file not found"));
}

// The cost the precheck adds before the first stage, against reading every frame as the stages
// do (a header read per image, a stat per LiDAR file, whatever the image size).
TEST(Precheck, CostsFarLessThanReadingTheFrames) {
    test::TempDir dir;
    constexpr std::size_t kFrames = 200;
    test::write_test_sequence(dir / "seq", kFrames);
    const io::SequenceReader sequence(dir / "seq");
    const auto start = std::chrono::steady_clock::now();
    const io::PrecheckReport report = io::precheck_sequence(sequence);
    const auto checked = std::chrono::steady_clock::now();
    for (std::size_t f = 0; f < kFrames; ++f)
        (void)sequence.read_frame(f);
    const auto read = std::chrono::steady_clock::now();
    const double check_ms = std::chrono::duration<double, std::milli>(checked - start).count();
    const double read_ms = std::chrono::duration<double, std::milli>(read - checked).count();
    const std::size_t files = report.lidar_files + report.image_files;
    std::printf("[ measure  ] precheck of %zu files: %.1f ms (%.3f ms a file); reading the %zu "
                "frames: %.1f ms\n",
                files, check_ms, check_ms / static_cast<double>(files), kFrames, read_ms);
    EXPECT_EQ(files, 3 * kFrames);
    EXPECT_LT(check_ms, read_ms);
}

}  // namespace
}  // namespace zopp
