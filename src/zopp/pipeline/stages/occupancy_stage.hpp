// SPDX-License-Identifier: MIT
// The occupancy stage (paper section 3.4): reads the run's points/ (lift) and boxes.json (boxes)
// with the sequence's LiDAR and poses, fuses the scene (zopp::occupancy) and writes
// occupancy/NNNNNN.npz in the Occ3D layout for every frame.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "zopp/occupancy/occupancy.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_occupancy_stage();

/// The "occupancy" config section <-> the config struct (every key, the struct's defaults).
[[nodiscard]] nlohmann::json occupancy_config_to_json(const occupancy::OccupancyConfig& config);
/// Throws io::InputError naming the key when a value is missing, of the wrong type or unusable
/// (occupancy::validate, the memory limit included).
[[nodiscard]] occupancy::OccupancyConfig occupancy_config_from_json(const nlohmann::json& section);
/// The section's table in docs/occupancy.md (key, default, meaning), generated from the keys.
[[nodiscard]] std::string occupancy_config_table();

}  // namespace zopp::pipeline
