// SPDX-License-Identifier: MIT
// The associate stage (paper 3.1.2): reads the vision stage's masks and masks/vision_tracks.json,
// gives every track the global id of its physical object across cameras and time
// (zopp::associate, method "paper" or "3d"), and writes masks/tracks.json.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "zopp/associate/association.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_associate_stage();

/// The associate section as JSON (from the struct's defaults), and back.
[[nodiscard]] nlohmann::json association_config_to_json(const associate::AssociationConfig& config);
/// Missing keys keep their defaults; throws io::InputError naming the key on a bad value.
[[nodiscard]] associate::AssociationConfig association_config_from_json(const nlohmann::json& json);
/// The section's table in docs/vision.md (key, default, meaning), generated from the keys.
[[nodiscard]] std::string association_config_table();

}  // namespace zopp::pipeline
