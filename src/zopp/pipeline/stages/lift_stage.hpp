// SPDX-License-Identifier: MIT
// The lift stage (paper section 3.2): masks/ (the 2D mask tracks with global ids) and the LiDAR
// points to points/NNNNNN.bin, one label per point of the frame's LiDAR files in sequence.json
// order. The algorithm is zopp::lift; this adapter reads and writes.
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "zopp/lift/lift.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_lift_stage();

/// The "lift" section's defaults, made from lift::LiftConfig.
[[nodiscard]] nlohmann::json lift_default_config();
/// The "lift" section to a config struct. Throws std::invalid_argument naming the key on a value
/// out of range.
[[nodiscard]] lift::LiftConfig lift_config_from_json(const nlohmann::json& section);

}  // namespace zopp::pipeline
