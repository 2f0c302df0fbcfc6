// SPDX-License-Identifier: MIT
// The boxes stage (paper 3.3): reads the lift stage's per-point labels (points/NNNNNN.bin), the
// sequence's LiDAR clouds and poses, runs boxes::interpret_boxes with point completion, and
// writes boxes.json. Config sections "boxes" and "completion".
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "zopp/boxes/interpret.hpp"
#include "zopp/completion/completion.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_boxes_stage();

/// The JSON defaults of the sections, made from the structs.
[[nodiscard]] nlohmann::json boxes_config_json(const boxes::BoxesConfig& config);
[[nodiscard]] nlohmann::json completion_config_json(const completion::CompletionConfig& config);
/// The structs from a resolved config (missing keys keep the struct defaults). Throws
/// io::InputError ("config: boxes.criterion: ...") for values out of range.
[[nodiscard]] boxes::BoxesConfig boxes_config_from(const nlohmann::json& config);
[[nodiscard]] completion::CompletionConfig completion_config_from(const nlohmann::json& config);

}  // namespace zopp::pipeline
