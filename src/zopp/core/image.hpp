// SPDX-License-Identifier: MIT
// A plain 8-bit interleaved image, so that the core and the stages need no image library.
#pragma once

#include <cstdint>
#include <vector>

namespace zopp::core {

struct Image8 {
    int width_px = 0;
    int height_px = 0;
    int channels = 3;                  ///< 3 = RGB (in that order), 1 = grey
    std::vector<std::uint8_t> pixels;  ///< row-major, width * height * channels bytes

    [[nodiscard]] bool empty() const { return pixels.empty(); }
};

/// A 16-bit single-channel image (instance masks: pixel = track id, 0 = none).
struct Image16 {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint16_t> pixels;  ///< row-major, width * height values
};

}  // namespace zopp::core
