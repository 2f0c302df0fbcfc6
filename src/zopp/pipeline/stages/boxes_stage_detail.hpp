// SPDX-License-Identifier: MIT
// Small helpers of the boxes stage's config translation (boxes_stage_config.cpp): one config
// error line, an optional section.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "zopp/io/error.hpp"

namespace zopp::pipeline::boxes_stage_detail {

/// One error line naming the config key: "config: boxes.KEY: PROBLEM".
[[noreturn]] inline void bad(const std::string& key, const std::string& problem) {
    throw io::InputError("config", key + ": " + problem);
}

/// config[name], or an empty object.
inline nlohmann::json section_of(const nlohmann::json& config, const char* name) {
    return config.is_object() && config.contains(name) ? config.at(name) : nlohmann::json::object();
}

}  // namespace zopp::pipeline::boxes_stage_detail
