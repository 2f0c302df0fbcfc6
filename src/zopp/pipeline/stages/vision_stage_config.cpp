// SPDX-License-Identifier: MIT
// The vision section's defaults, the prompts: section and the noise profiles' JSON form.
#include "zopp/io/error.hpp"
#include "zopp/pipeline/config_table.hpp"
#include "zopp/pipeline/stages/vision_stage.hpp"
#include "zopp/pipeline/stages/vision_stage_detail.hpp"
#include "zopp/pipeline/stages/vision_stage_torch.hpp"
#include "zopp/vision/prompt_synonyms.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;

// A noise profile's keys (pipeline/config_table.hpp): its JSON both ways comes from here.
template <typename Visit>
void for_each_key(vision::NoiseProfile& p, Visit&& visit) {
    visit("min_height", p.min_height, "detection starts at this mask height (image fraction)");
    visit("full_height", p.full_height, "detection is at its best from this height");
    visit("detect_max", p.detect_max, "best detection probability at a keyframe");
    visit("min_area", p.min_area, "masks below this image fraction are never detected");
    visit("memory_frames", p.memory_frames, "frames an object may hide and keep its id");
    visit("sam_gap_frames", p.sam_gap_frames, "the detector runs every this many frames");
    visit("lose_small", p.lose_small, "per-frame loss probability of a small object");
    visit("lose_base", p.lose_base, "per-frame loss probability of any object");
    visit("id_switch", p.id_switch, "per-frame id switch probability");
    visit("boundary_flip", p.boundary_flip, "boundary pixels taking the neighbour's label");
    visit("dilate", p.dilate, "per instance and frame, probability the mask grows a pixel");
    visit("erode", p.erode, "per instance and frame, probability the mask shrinks a pixel");
    visit("class_confusion", p.class_confusion, "a track taking a similar class");
    visit("embedding_dim", p.embedding_dim, "appearance embedding size");
    visit("class_share", p.class_share, "expected cosine of two objects of a class");
    visit("track_noise", p.track_noise, "per-track embedding noise");
}

}  // namespace

namespace vision_detail {

Json vision_defaults() {
    Json profiles = Json::object();
    for (const std::string_view name : vision::builtin_profile_names())
        profiles[std::string(name)] = noise_profile_to_json(*vision::builtin_profile(name));
    Json defaults = {{"backend", "auto"}, {"profile", "samtrack"},   {"seed", 1},
                     {"import_path", ""}, {"import_format", "auto"}, {"profiles", profiles}};
    defaults.update(torch_vision_defaults());
    return defaults;
}

}  // namespace vision_detail

std::vector<vision::Prompt> prompts_from_config(const Json& config) {
    if (!config.contains("prompts") || config["prompts"].empty()) return vision::default_prompts();
    const Json& section = config["prompts"];
    if (!section.is_object())
        throw io::InputError("config", "prompts: expected {text: class, ...}");
    std::vector<vision::Prompt> prompts;
    for (const auto& [text, value] : section.items()) {
        if (!value.is_string()) {
            throw io::InputError("config", "prompts." + text + ": expected a class name");
        }
        const std::string name = value.get<std::string>();
        const auto id = vision::class_of_phrase(name);
        if (!id || *id == core::ClassId::kUnlabeled) {
            throw io::InputError(
                "config", "prompts." + text + ": \"" + name + "\" is not a class of the taxonomy");
        }
        prompts.push_back({text, *id});
    }
    return prompts;
}

Json noise_profile_to_json(const vision::NoiseProfile& p) {
    return config_to_json(p, [](vision::NoiseProfile& c, auto&& visit) { for_each_key(c, visit); });
}

vision::NoiseProfile noise_profile_from_json(const Json& j, std::string_view name) {
    return config_from_json<vision::NoiseProfile>(
        j, "vision.profiles." + std::string(name),
        [](vision::NoiseProfile& c, auto&& visit) { for_each_key(c, visit); });
}

}  // namespace zopp::pipeline
