// SPDX-License-Identifier: MIT
// Image files: 8-bit RGB or grey (camera images, semantic masks) and 16-bit grey (instance
// masks: pixel = track id), through OpenCV's codecs; JPEG decoding through libjpeg-turbo
// directly (jpeg_decode.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "zopp/core/image.hpp"

namespace zopp::io {

/// A 16-bit single-channel image (pixel = track id, 0 = none); the core's type, so that the
/// stage libraries can hold masks without an image library.
using Image16 = core::Image16;

/// More pixels than any camera of a driving log (8192 x 8192): an image header that declares more
/// is a corrupt or hostile file, refused before a decoder allocates what the header claims.
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;

/// Reads a JPEG or PNG as 8-bit RGB (channels = 3) or, with grey = true, as one channel.
/// Throws InputError if the file is missing or cannot be decoded.
[[nodiscard]] core::Image8 read_image8(const std::filesystem::path& path, bool grey = false);
/// The same into image, whose pixel storage is reused when the size is unchanged (a camera's
/// frames: no per-image allocation).
void read_image8(const std::filesystem::path& path, core::Image8& image, bool grey = false);

/// The pixel size of an image file.
struct ImageSize {
    int width_px = 0;
    int height_px = 0;
};

/// The size of a PNG or JPEG from its header alone (PNG IHDR, JPEG start-of-frame), without
/// decoding the pixels: a converter checks every image of a log against its calibration cheaply.
/// Throws InputError if the file is missing or is neither format.
[[nodiscard]] ImageSize read_image_size(const std::filesystem::path& path);
/// The same from an image's bytes in memory (an image inside another file); path names it in
/// errors.
[[nodiscard]] ImageSize read_image_size(const std::filesystem::path& path,
                                        std::span<const std::uint8_t> bytes);

/// Writes an 8-bit image as PNG (lossless) or JPEG (by the extension), atomically.
void write_image8(const std::filesystem::path& path,
                  const core::Image8& image,
                  int jpeg_quality = 95);

/// Encodes an 8-bit image to PNG bytes (deterministic for the same pixels).
[[nodiscard]] std::vector<std::uint8_t> encode_png8(const core::Image8& image);

/// Encodes an 8-bit image to JPEG bytes at quality (1-100).
[[nodiscard]] std::vector<std::uint8_t> encode_jpeg8(const core::Image8& image, int quality);

/// Reads a 16-bit single-channel PNG. Throws InputError if the file is not one.
[[nodiscard]] Image16 read_png16(const std::filesystem::path& path);
void write_png16(const std::filesystem::path& path, const Image16& image);

}  // namespace zopp::io
