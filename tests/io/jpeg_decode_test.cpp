// SPDX-License-Identifier: MIT
// JPEGs read through libjpeg-turbo directly (io/jpeg_decode) give exactly OpenCV's pixels, the
// decoder zopp used before: colour and grey, chroma-subsampled and progressive files, odd sizes,
// and the real Waymo camera image where ../shared/data has it.
#include <cstring>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"

namespace zopp::io {
namespace {

// What read_image8 returned through OpenCV: imdecode (BGR or grey), then BGR -> RGB.
core::Image8 opencv_read(const std::filesystem::path& path, bool grey) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    cv::Mat m = cv::imdecode(
        bytes, (grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR) | cv::IMREAD_IGNORE_ORIENTATION);
    if (!grey) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
    core::Image8 image{m.cols, m.rows, grey ? 1 : 3, {}};
    const std::size_t row = static_cast<std::size_t>(m.cols * image.channels);
    for (int r = 0; r < m.rows; ++r)
        image.pixels.insert(image.pixels.end(), m.ptr(r), m.ptr(r) + row);
    return image;
}

void expect_same_as_opencv(const std::filesystem::path& path) {
    for (const bool grey : {false, true}) {
        const core::Image8 expected = opencv_read(path, grey);
        core::Image8 got{1, 1, 3, std::vector<std::uint8_t>(3, 9)};  // reused storage
        read_image8(path, got, grey);
        EXPECT_EQ(got.width_px, expected.width_px) << path;
        EXPECT_EQ(got.height_px, expected.height_px) << path;
        EXPECT_EQ(got.channels, expected.channels) << path;
        EXPECT_TRUE(got.pixels == expected.pixels) << path << (grey ? " grey" : " colour");
    }
}

cv::Mat pattern(int width, int height, int type) {
    cv::Mat m(height, width, type);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width * m.channels(); ++x)
            m.ptr(y)[x] = static_cast<std::uint8_t>((x * 7 + y * 13 + (x * y) % 31) & 0xFF);
    return m;
}

TEST(JpegDecode, SamePixelsAsOpenCv) {
    test::TempDir dir;
    const cv::Mat colour = pattern(97, 61, CV_8UC3);
    cv::imwrite((dir / "baseline.jpg").string(), colour, {cv::IMWRITE_JPEG_QUALITY, 90});
    cv::imwrite((dir / "progressive.jpg").string(), colour,
                {cv::IMWRITE_JPEG_PROGRESSIVE, 1, cv::IMWRITE_JPEG_QUALITY, 75});
    cv::imwrite((dir / "grey.jpg").string(), pattern(64, 33, CV_8UC1));
    for (const char* name : {"baseline.jpg", "progressive.jpg", "grey.jpg"})
        expect_same_as_opencv(dir / name);
}

TEST(JpegDecode, SamePixelsAsOpenCvOnARealCameraImage) {
    const std::filesystem::path real = std::filesystem::path(ZOPP_SOURCE_DIR) /
                                       "../shared/data/waymo/pvps_one_frame/derived/images";
    if (!std::filesystem::exists(real)) GTEST_SKIP() << "no ../shared/data/waymo samples";
    expect_same_as_opencv(real / "FRONT.jpg");  // 1920 x 1280, 4:2:0
}

TEST(JpegDecode, AFileLibjpegRefusesIsOneInputError) {
    test::TempDir dir;
    std::vector<std::uint8_t> bytes;
    cv::imencode(".jpg", pattern(16, 16, CV_8UC3), bytes);
    // Overwrite the first quantisation table's marker (FF DB) with an undefined one (FF 02):
    // the stream keeps its start and end markers but cannot be decoded.
    for (std::size_t i = 2; i + 1 < bytes.size(); ++i) {
        if (bytes[i] == 0xFF && bytes[i + 1] == 0xDB) {
            bytes[i + 1] = 0x02;
            break;
        }
    }
    write_file_atomic(dir / "broken.jpg", bytes);
    core::Image8 image;
    EXPECT_THAT([&] { read_image8(dir / "broken.jpg", image); },
                ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("cannot decode")));
}

}  // namespace
}  // namespace zopp::io
