// SPDX-License-Identifier: MIT
// LZF, the byte-oriented compression of liblzf that PCD's binary_compressed data uses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace zopp::io::pointcloud {

/// LZF decompression (the format of liblzf, which PCD's binary_compressed uses): exactly
/// output_size bytes from input. Throws InputError naming path if input is corrupt or decodes to
/// another size.
[[nodiscard]] std::vector<std::uint8_t> lzf_decompress(const std::filesystem::path& path,
                                                       const std::uint8_t* input,
                                                       std::size_t input_size,
                                                       std::size_t output_size);

}  // namespace zopp::io::pointcloud
