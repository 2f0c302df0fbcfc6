// SPDX-License-Identifier: MIT
#include "zopp/pipeline/synth_scenario.hpp"

#include <limits>
#include <type_traits>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/builtin_scenarios.hpp"
#include "zopp/pipeline/config.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;

Json& slot(Json& tree, const char* section) {
    return section[0] == '\0' ? tree : tree[section];
}

}  // namespace

Json scenario_to_json(const synth::Scenario& scenario) {
    Json tree = Json::object();
    synth::visit_scenario(scenario, [&](const char* section, const char* key, const auto& value) {
        slot(tree, section)[key] = value;
    });
    return tree;
}

synth::Scenario scenario_from_json(const Json& tree, const std::filesystem::path& source) {
    synth::Scenario scenario;
    synth::visit_scenario(scenario, [&](const char* section, const char* key, auto& value) {
        const Json& node = section[0] == '\0' ? tree : tree.at(section);
        const Json& v = node.at(key);
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, int>) {
            const auto wide = v.get<std::int64_t>();
            if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
                throw io::InputError(source, std::string(section) + (section[0] ? "." : "") + key +
                                                 ": integer out of range");
            }
            value = static_cast<int>(wide);
        } else {
            value = v.get<T>();
        }
    });
    if (const std::string problem = synth::validate_scenario(scenario); !problem.empty()) {
        throw io::InputError(source, problem);
    }
    return scenario;
}

std::vector<std::string> builtin_scenario_names() {
    std::vector<std::string> names;
    for (const EmbeddedFile& file : kBuiltinScenarios)
        names.emplace_back(file.name);
    return names;
}

std::string_view builtin_scenario_text(std::string_view name) {
    for (const EmbeddedFile& file : kBuiltinScenarios) {
        if (file.name == name) return file.text;
    }
    return {};
}

synth::Scenario load_scenario(const std::string& name_or_file) {
    const Json defaults = scenario_to_json(synth::Scenario{});
    const std::string_view builtin = builtin_scenario_text(name_or_file);
    if (!builtin.empty()) {
        const std::filesystem::path source = "scenarios/" + name_or_file + ".yaml";
        const Json overlay = parse_config_text(std::string(builtin), source);
        return scenario_from_json(overlay_config(defaults, overlay, source), source);
    }
    const std::filesystem::path path = name_or_file;
    const bool looks_like_file = name_or_file.find('/') != std::string::npos ||
                                 path.has_extension() || std::filesystem::exists(path);
    if (!looks_like_file) {
        std::string names;
        for (const std::string& name : builtin_scenario_names())
            names += (names.empty() ? "" : ", ") + name;
        throw io::InputError("--scenario", "unknown scenario '" + name_or_file + "' (built-in: " +
                                               names + "; or the path of a .yaml or .json file)");
    }
    Json overlay = load_config_file(path);
    if (!overlay.contains("name")) overlay["name"] = path.stem().string();
    return scenario_from_json(overlay_config(defaults, overlay, path), path);
}

}  // namespace zopp::pipeline
