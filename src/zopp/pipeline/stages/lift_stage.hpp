// SPDX-License-Identifier: MIT
// The lift stage (paper section 3.2): masks/ (the 2D mask tracks with global ids) and the LiDAR
// points to points/NNNNNN.bin, one label per point of the frame's LiDAR files in sequence.json
// order. The algorithm is zopp::lift; this adapter reads and writes.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "zopp/lift/lift.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_lift_stage();

/// The "lift" section's defaults, made from lift::LiftConfig.
[[nodiscard]] nlohmann::json lift_default_config();
/// A config as its "lift" section, every key.
[[nodiscard]] nlohmann::json lift_config_to_json(const lift::LiftConfig& config);
/// The "lift" section to a config struct; a missing key keeps the struct's default. Throws
/// io::InputError (file "config") naming "lift.KEY" on a wrong type, an unknown name or a value
/// out of range.
[[nodiscard]] lift::LiftConfig lift_config_from_json(const nlohmann::json& section);
/// The docs' table of the section (docs/lift.md, between its generated markers).
[[nodiscard]] std::string lift_config_table();

}  // namespace zopp::pipeline
