// SPDX-License-Identifier: MIT
// The vision stage (paper 3.1.1): per-camera 2D mask tracks into the run folder, from one of the
// backends of vision.backend: "oracle" (emulated SAM-Track from the sequence's gt/masks),
// "import" (zopp's masks format or SAM-Track's own output), or "auto" (the default: the oracle
// with the samtrack profile where gt/masks exists, else an error saying how to supply 2D
// results). Writes masks/<CAMERA>/NNNNNN.png, NNNNNN_semantic.png and masks/vision_tracks.json
// (zopp-mask-tracks/1, global ids 0: the associate stage gives them).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/pipeline/stage.hpp"
#include "zopp/vision/oracle.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_vision_stage();

/// The prompts of a config's `prompts:` section (text -> class name); an empty section means the
/// taxonomy's default prompts. Throws io::InputError for a class name not in the taxonomy.
[[nodiscard]] std::vector<vision::Prompt> prompts_from_config(const nlohmann::json& config);

/// The JSON form of a noise profile, and back (pipeline/config_table.hpp: a missing key keeps
/// NoiseProfile's default, the samtrack profile's value; a wrong type is an io::InputError naming
/// "vision.profiles.NAME.key").
[[nodiscard]] nlohmann::json noise_profile_to_json(const vision::NoiseProfile& profile);
[[nodiscard]] vision::NoiseProfile noise_profile_from_json(const nlohmann::json& json,
                                                           std::string_view name = "custom");

/// The docs' tables of the vision section's keys (docs/vision.md, between its generated markers).
[[nodiscard]] std::string vision_config_tables();

}  // namespace zopp::pipeline
