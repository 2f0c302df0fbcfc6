// SPDX-License-Identifier: MIT
// The text lines of a point file's header (PCD, PLY), one at a time, counted for error messages
// ("header line N: ..."); where the header ends is each format's own rule.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zopp/io/error.hpp"

namespace zopp::io::pointcloud::detail {

class TextLines {
  public:
    TextLines(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes)
        : path_(path), bytes_(bytes) {}

    /// The next line without its "\n" (or "\r\n"); nullopt at the end of the bytes.
    std::optional<std::string> next() {
        if (offset_ >= bytes_.size()) return std::nullopt;
        const std::size_t start = offset_;
        while (offset_ < bytes_.size() && bytes_[offset_] != '\n')
            ++offset_;
        std::string line(bytes_.begin() + static_cast<std::ptrdiff_t>(start),
                         bytes_.begin() + static_cast<std::ptrdiff_t>(offset_));
        newline_ = offset_ < bytes_.size();
        if (newline_) ++offset_;
        ++line_number_;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
    }
    /// Whether the last line read ended with a newline (not at the end of the bytes).
    [[nodiscard]] bool newline_terminated() const { return newline_; }
    [[nodiscard]] InputError error(const std::string& problem) const {
        return InputError(path_, "header line " + std::to_string(line_number_) + ": " + problem);
    }
    [[nodiscard]] std::size_t line_number() const { return line_number_; }
    /// The first byte after the last line read.
    [[nodiscard]] std::size_t offset() const { return offset_; }

  private:
    const std::filesystem::path& path_;
    const std::vector<std::uint8_t>& bytes_;
    std::size_t offset_ = 0;
    std::size_t line_number_ = 0;
    bool newline_ = false;
};

}  // namespace zopp::io::pointcloud::detail
