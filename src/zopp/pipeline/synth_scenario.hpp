// SPDX-License-Identifier: MIT
// Synth scenarios as configuration: the defaults tree comes from synth::Scenario's defaults,
// the built-in scenarios (scenarios/*.yaml, embedded at build time) and user files are laid over
// it with the config rules (unknown keys and wrong types are errors), then the values are
// checked (synth::validate_scenario).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/synth/scenario.hpp"

namespace zopp::pipeline {

/// The configuration tree of a scenario (sections street, ego, population, ...).
[[nodiscard]] nlohmann::json scenario_to_json(const synth::Scenario& scenario);

/// A scenario from a resolved tree; source names the file in errors. Throws io::InputError if a
/// value is out of range.
[[nodiscard]] synth::Scenario scenario_from_json(const nlohmann::json& tree,
                                                 const std::filesystem::path& source);

/// The Markdown tables of docs/synth.md: one per section, key, default and meaning (a test
/// compares them with the doc).
[[nodiscard]] std::string scenario_config_tables();

/// Names of the built-in scenarios ("default", "dense", "sparse-far").
[[nodiscard]] std::vector<std::string> builtin_scenario_names();

/// The text of a built-in scenario file (empty if there is no such scenario).
[[nodiscard]] std::string_view builtin_scenario_text(std::string_view name);

/// A built-in scenario by name, or a YAML/JSON file by path (anything with a '/' or an extension,
/// or an existing file). A file without a `name` is named after its stem. Throws io::InputError
/// for an unknown name, a missing or malformed file, unknown keys and bad values.
[[nodiscard]] synth::Scenario load_scenario(const std::string& name_or_file);

}  // namespace zopp::pipeline
