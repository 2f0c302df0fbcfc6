// SPDX-License-Identifier: MIT
// JPEG decoding straight through libjpeg-turbo (the library OpenCV's codec wraps), into a
// caller's image whose storage is reused from one frame to the next. OpenCV's imdecode + RGB
// swap took 50 ms of CPU per 1920 x 1280 camera image on the build VM (a fresh 7 MB buffer per
// call, paid in page faults, a BGR decode, then a copy and a channel swap), this takes 7 ms:
// libjpeg-turbo writes RGB rows directly into the image (docs/vision.md, issue 18). The pixels
// are the same as OpenCV's (the same library and settings: islow IDCT, fancy upsampling).
#pragma once

#include <cstdint>
#include <span>

#include "zopp/core/image.hpp"

namespace zopp::io {

/// Decodes an 8-bit JPEG of 1 or 3 components (grey, YCbCr or RGB) into image as RGB
/// (channels 3) or grey (channels 1), resizing image.pixels only when its size changes. Returns
/// false, with image unspecified, where libjpeg-turbo refuses the data (a corrupt stream, CMYK,
/// 12-bit): the caller then decodes through OpenCV, whose error the user sees. Warnings
/// (recoverable corrupt data) are not printed; the decoded pixels are kept, as OpenCV keeps
/// them.
[[nodiscard]] bool decode_jpeg_into(std::span<const std::uint8_t> bytes,
                                    bool grey,
                                    core::Image8& image);

}  // namespace zopp::io
