// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages.hpp"

#include <stdexcept>
#include <string>

#include "zopp/pipeline/stages/associate_stage.hpp"
#include "zopp/pipeline/stages/vision_stage.hpp"
#include "zopp/pipeline/stages/lift_stage.hpp"
#include "zopp/pipeline/stages/boxes_stage.hpp"
#include "zopp/pipeline/stages/occupancy_stage.hpp"

namespace zopp::pipeline {

std::vector<std::unique_ptr<Stage>> make_stages() {
    std::vector<std::unique_ptr<Stage>> stages;
    // One line per stage, in pipeline order (vision, associate, lift, boxes, occupancy).
    stages.push_back(make_vision_stage());
    stages.push_back(make_associate_stage());
    stages.push_back(make_lift_stage());
    stages.push_back(make_boxes_stage());
    stages.push_back(make_occupancy_stage());
    return stages;
}

nlohmann::json default_run_config() {
    nlohmann::json config = nlohmann::json::object();
    for (const std::unique_ptr<Stage>& stage : make_stages()) {
        // Held in a variable: items() of a temporary would dangle in the range-for.
        // Bound to a local: items() of the temporary would dangle.
        const nlohmann::json defaults = stage->default_config();
        for (const auto& [section, values] : defaults.items()) {
            if (config.contains(section)) {
                throw std::logic_error("config section '" + section + "' defined twice (stage " +
                                       std::string(stage->name()) + ")");
            }
            config[section] = values;
        }
    }
    return config;
}

}  // namespace zopp::pipeline
