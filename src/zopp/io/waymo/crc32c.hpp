// SPDX-License-Identifier: MIT
// CRC-32C (Castagnoli), the checksum of the TFRecord container. Not in zlib (whose crc32 uses
// the IEEE polynomial) nor in any Debian package, so it is computed here with a 256-entry table.
#pragma once

#include <cstdint>
#include <span>

namespace zopp::io::waymo {

/// CRC-32C of bytes (reflected polynomial 0x82F63B78, initial and final XOR 0xFFFFFFFF):
/// crc32c("123456789") = 0xE3069283.
[[nodiscard]] std::uint32_t crc32c(std::span<const std::uint8_t> bytes);

/// TFRecord's masked CRC: ((crc >> 15) | (crc << 17)) + 0xa282ead8, so that a CRC stored inside
/// data that is itself checksummed does not produce degenerate checksums.
[[nodiscard]] std::uint32_t masked_crc32c(std::span<const std::uint8_t> bytes);

}  // namespace zopp::io::waymo
