// SPDX-License-Identifier: MIT
// The boxes stage (paper 3.3): reads the lift stage's per-point labels (points/NNNNNN.bin), the
// sequence's LiDAR clouds and poses, runs boxes::interpret_boxes with point completion, and
// writes boxes.json. Config sections "boxes" and "completion".
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "zopp/boxes/interpret.hpp"
#include "zopp/completion/completion.hpp"
#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

[[nodiscard]] std::unique_ptr<Stage> make_boxes_stage();

/// Where the boxes stage's per-point labels come from (boxes.labels): the lift stage's RUN/points,
/// or the sequence's truth labels SEQ/gt/points (the boxes stage measured alone, docs/boxes.md).
enum class LabelSource { kRun, kTruth };
/// Poses with a poor z (boxes.level_poses; docs/boxes.md "Poses with a poor z"): off; fuse, the
/// frames registered through their ground for the interpretation, boxes written through the log's
/// own poses; full, written through the levelled poses too.
enum class PoseLevelling { kOff, kFuse, kFull };
/// The boxes section's keys that belong to the stage, not to boxes::BoxesConfig.
struct BoxesStageKeys {
    LabelSource labels = LabelSource::kRun;
    PoseLevelling level_poses = PoseLevelling::kOff;
};

/// The JSON defaults of the sections, made from the structs.
[[nodiscard]] nlohmann::json boxes_config_json(const boxes::BoxesConfig& config);
[[nodiscard]] nlohmann::json completion_config_json(const completion::CompletionConfig& config);
/// The structs from a resolved config (missing keys keep the struct defaults). Throws
/// io::InputError ("config: boxes.criterion: ...") for values out of range.
[[nodiscard]] boxes::BoxesConfig boxes_config_from(const nlohmann::json& config);
[[nodiscard]] completion::CompletionConfig completion_config_from(const nlohmann::json& config);
[[nodiscard]] BoxesStageKeys boxes_stage_keys_from(const nlohmann::json& config);
/// The docs' tables of the sections (docs/boxes.md, between its generated markers).
[[nodiscard]] std::string boxes_config_tables();

}  // namespace zopp::pipeline
