// SPDX-License-Identifier: MIT
#include "zopp/io/error.hpp"

namespace zopp::io {

InputError::InputError(const std::filesystem::path& file, const std::string& problem)
    : std::runtime_error(file.string() + ": " + problem), file_(file), problem_(problem) {}

}  // namespace zopp::io
