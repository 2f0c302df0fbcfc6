// SPDX-License-Identifier: MIT
// The one error type for bad input. Its message is the line a user sees: "FILE: problem".
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace zopp::io {

class InputError : public std::runtime_error {
  public:
    /// file: the file at fault (or folder, for a missing file); problem: what is wrong, naming
    /// the field where there is one ("cameras[1].K: expected 4 numbers, got 3").
    InputError(const std::filesystem::path& file, const std::string& problem);

    [[nodiscard]] const std::filesystem::path& file() const { return file_; }
    [[nodiscard]] const std::string& problem() const { return problem_; }

  private:
    std::filesystem::path file_;
    std::string problem_;
};

}  // namespace zopp::io
