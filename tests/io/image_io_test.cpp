// SPDX-License-Identifier: MIT
#include "zopp/io/image_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io {
namespace {

TEST(ImageIo, Png8KeepsRgbOrder) {
    test::TempDir dir;
    core::Image8 image{2, 1, 3, {255, 0, 0, 0, 0, 255}};  // red, blue
    write_image8(dir / "a.png", image);
    const core::Image8 back = read_image8(dir / "a.png");
    EXPECT_EQ(back.pixels, image.pixels);
    EXPECT_EQ(back.channels, 3);
    const core::Image8 grey = read_image8(dir / "a.png", /*grey=*/true);
    EXPECT_EQ(grey.channels, 1);
    EXPECT_EQ(grey.pixels.size(), 2U);
}

TEST(ImageIo, Png16KeepsTrackIds) {
    test::TempDir dir;
    const Image16 mask{3, 2, {0, 1, 65535, 300, 0, 42}};
    write_png16(dir / "mask.png", mask);
    const Image16 back = read_png16(dir / "mask.png");
    EXPECT_EQ(back.width_px, 3);
    EXPECT_EQ(back.pixels, mask.pixels);
    // An 8-bit PNG is not a track-id mask.
    write_image8(dir / "rgb.png", core::Image8{1, 1, 3, {1, 2, 3}});
    EXPECT_THAT([&] { (void)read_png16(dir / "rgb.png"); },
                ::testing::ThrowsMessage<InputError>(
                    ::testing::HasSubstr("expected a 16-bit single-channel PNG")));
}

}  // namespace
}  // namespace zopp::io
