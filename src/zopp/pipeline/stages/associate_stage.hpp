// SPDX-License-Identifier: MIT
// The associate stage (paper 3.1.2): reads the vision stage's masks and masks/vision_tracks.json,
// gives every track the global id of its physical object across cameras and time
// (zopp::associate, method "paper" or "3d"), and writes masks/tracks.json.
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "zopp/associate/association.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_associate_stage();

/// The associate section as JSON (from the struct's defaults), and back.
[[nodiscard]] nlohmann::json association_config_to_json(const associate::AssociationConfig& config);
[[nodiscard]] associate::AssociationConfig association_config_from_json(const nlohmann::json& json);

}  // namespace zopp::pipeline
