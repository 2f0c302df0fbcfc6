// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>

namespace zopp::test {

/// A fresh folder under the system temp dir, removed with its contents on destruction.
class TempDir {
  public:
    TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    ~TempDir();
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    [[nodiscard]] std::filesystem::path operator/(const std::filesystem::path& p) const {
        return path_ / p;
    }

  private:
    std::filesystem::path path_;
};

}  // namespace zopp::test
