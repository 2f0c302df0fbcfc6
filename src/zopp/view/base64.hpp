// SPDX-License-Identifier: MIT
// Base64 (RFC 4648, standard alphabet, padded): how the viewer embeds binary data in HTML.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace zopp::view {

/// The base64 text of bytes (4 characters per 3 bytes, '=' padded).
[[nodiscard]] std::string base64_encode(std::span<const std::uint8_t> bytes);

}  // namespace zopp::view
