// SPDX-License-Identifier: MIT
// Configuration: one tree of sections, one per stage ("lift", "boxes", ...), whose defaults come
// from each stage's config struct (the paper's values, defined once, in the struct). A YAML or
// JSON file and then --set key=value overrides are laid over the defaults. Every key must exist
// in the defaults and keep its type, so a typo is an error, never a silently ignored setting.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zopp::pipeline {

using Json = nlohmann::json;

/// Parses "a.b.c=value". The value is read as a YAML scalar or flow sequence ("0.25", "false",
/// "[1, 2]", "oracle"). Throws std::invalid_argument (a usage error) if there is no '=' or key.
struct Override {
    std::vector<std::string> key_path;
    std::string value_text;
};
[[nodiscard]] Override parse_override(const std::string& text);

/// Loads a YAML or JSON config file (YAML is a superset of JSON) into a JSON tree. Throws
/// io::InputError naming the file and the line on a syntax error.
[[nodiscard]] Json load_config_file(const std::filesystem::path& path);

/// Parses YAML or JSON text as load_config_file does; source names it in errors (an embedded
/// file, such as a built-in scenario).
[[nodiscard]] Json parse_config_text(const std::string& text, const std::filesystem::path& source);

/// Lays overlay over defaults with the rules of resolve_config (unknown keys and type
/// mismatches throw io::InputError naming source and the key).
[[nodiscard]] Json overlay_config(const Json& defaults,
                                  const Json& overlay,
                                  const std::filesystem::path& source);

/// Lays file (if any) and overrides over defaults. Throws io::InputError naming the file (or
/// "--set") and the key for unknown keys and type mismatches.
[[nodiscard]] Json resolve_config(const Json& defaults,
                                  const std::optional<std::filesystem::path>& file,
                                  const std::vector<std::string>& overrides);

}  // namespace zopp::pipeline
