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

using vision_detail::ImportFormat;
using vision_detail::VisionBackend;
using vision_detail::VisionSettings;

constexpr EnumNames<VisionBackend, 4> kBackendNames{{{"auto", VisionBackend::kAuto},
                                                     {"oracle", VisionBackend::kOracle},
                                                     {"import", VisionBackend::kImport},
                                                     {"torch", VisionBackend::kTorch}}};
constexpr EnumNames<ImportFormat, 3> kImportFormatNames{{{"auto", ImportFormat::kAuto},
                                                         {"zopp", ImportFormat::kZopp},
                                                         {"samtrack", ImportFormat::kSamTrack}}};

template <typename Visit>
void for_each_key(VisionSettings& c, Visit&& visit) {
    visit("backend", c.backend, kBackendNames,
          "`oracle` (synthetic truth masks with a noise profile), `import` (2D results made "
          "elsewhere), `torch` (TorchScript models); `auto`: the oracle where the sequence has "
          "gt/masks");
    visit("profile", c.profile, "the oracle's noise profile (a key of `profiles`)");
    visit("seed", c.seed, "the oracle's random seed");
    visit("import_path", c.import_path, "the import's folder of 2D results");
    visit("import_format", c.import_format, kImportFormatNames,
          "`zopp` (DIR/tracks.json + DIR/CAMERA/NNNNNN.png), `samtrack` (SAM-Track's output); "
          "`auto`: zopp where DIR/tracks.json exists");
}

template <typename Visit>
void for_each_key(TorchVisionConfig& c, Visit&& visit) {
    visit("detector", c.detector, "torch: the zopp-detector/1 TorchScript file");
    visit("segmenter", c.segmenter, "torch: the zopp-segmenter/1 TorchScript file");
    visit("device", c.device, "torch: `cpu` or `cuda`");
}

template <typename Visit>
void for_each_key(vision::DetectionConfig& c, Visit&& visit) {
    visit("box_threshold", c.box_threshold, "a box is kept if its score reaches it");
    visit("text_threshold", c.text_threshold, "... and its prompt's own score reaches this");
    visit("max_box_fraction", c.max_box_fraction,
          "boxes larger than this fraction of the image are dropped");
    visit("nms_iou", c.nms_iou, "per prompt, a box overlapping a stronger one more is dropped");
    visit("max_detections", c.max_detections, "per image, strongest first");
}

template <typename Visit>
void for_each_key(vision::TrackerConfig& c, Visit&& visit) {
    visit("detect_every", c.detect_every, "sam_gap: frames between detections (the first is one)");
    visit("min_area_fraction", c.min_area_fraction,
          "min_area (200 px of 1920 x 1280) as a fraction of the image");
    visit("min_new_fraction", c.min_new_fraction,
          "min_new_obj_iou: share of a new mask outside the tracks");
    visit("max_tracks", c.max_tracks, "max_obj_num");
    visit("match_iou", c.match_iou, "a detection continues a track if their masks overlap so");
    visit("appearance_weight", c.appearance_weight, "similarity = (1 - w) IoU + w max(0, cosine)");
    visit("lost_frames", c.lost_frames, "a track with no pixels is re-prompted this many frames");
    visit("box_margin", c.box_margin, "the re-prompt box grows by this fraction per side");
    visit("unconfirmed_detections", c.unconfirmed_detections,
          "a track no detection confirms at this many detection frames in a row ends; 0 = never");
}

constexpr auto kKeys = [](auto& c, auto&& visit) { for_each_key(c, visit); };

}  // namespace

namespace vision_detail {

Json vision_defaults() {
    Json profiles = Json::object();
    for (const std::string_view name : vision::builtin_profile_names())
        profiles[std::string(name)] = noise_profile_to_json(*vision::builtin_profile(name));
    Json defaults = config_to_json(VisionSettings{}, kKeys);
    defaults["profiles"] = profiles;
    defaults.update(torch_vision_defaults());
    return defaults;
}

VisionSettings vision_settings_from(const Json& section) {
    VisionSettings settings;
    read_config_keys(section, "vision", settings, kKeys);
    return settings;
}

}  // namespace vision_detail

Json torch_vision_defaults() {
    const TorchVisionConfig d;
    Json section = config_to_json(d, kKeys);
    section["detection"] = config_to_json(d.detection, kKeys);
    section["tracker"] = config_to_json(d.tracker, kKeys);
    return section;
}

TorchVisionConfig torch_vision_config(const Json& vision) {
    TorchVisionConfig c;
    read_config_keys(vision, "vision", c, kKeys);
    read_config_keys(section_of(vision, "detection"), "vision.detection", c.detection, kKeys);
    read_config_keys(section_of(vision, "tracker"), "vision.tracker", c.tracker, kKeys);
    return c;
}

std::string vision_config_tables() {
    return "`vision`:\n\n" + config_markdown_table<VisionSettings>(kKeys) +
           "\n`vision`, the torch backend's:\n\n" +
           config_markdown_table<TorchVisionConfig>(kKeys) + "\n`vision.detection`:\n\n" +
           config_markdown_table<vision::DetectionConfig>(kKeys) + "\n`vision.tracker`:\n\n" +
           config_markdown_table<vision::TrackerConfig>(kKeys);
}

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
    return config_to_json(p, kKeys);
}

vision::NoiseProfile noise_profile_from_json(const Json& j, std::string_view name) {
    return config_from_json<vision::NoiseProfile>(j, "vision.profiles." + std::string(name), kKeys);
}

}  // namespace zopp::pipeline
