// SPDX-License-Identifier: MIT
// The stage registry: zopp's stages in pipeline order (docs/architecture.md) and the default
// configuration made of their sections. Each stage's adapter is in stages/<name>_stage.*.
#pragma once

#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/pipeline/stage.hpp"

namespace zopp::pipeline {

/// Every stage, in the order they run: vision, associate, lift, boxes, occupancy.
[[nodiscard]] std::vector<std::unique_ptr<Stage>> make_stages();

/// The merged default_config() of every stage: the defaults `zopp run` lays a config file and
/// --set over. Throws std::logic_error if two stages define the same section.
[[nodiscard]] nlohmann::json default_run_config();

}  // namespace zopp::pipeline
