// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/vision_stage.hpp"

#include <algorithm>

#include "zopp/io/error.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/stages/vision_stage_detail.hpp"
#include "zopp/pipeline/stages/vision_stage_torch.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;
using namespace vision_detail;

// Every file under dir (sorted), as path:size:mtime lines: the import's fingerprint.
std::string folder_stamp(const std::filesystem::path& dir) {
    std::error_code error;
    if (!std::filesystem::is_directory(dir, error)) return "";
    std::vector<std::string> stamps;
    for (auto it = std::filesystem::recursive_directory_iterator(dir, error);
         !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
        if (it->is_regular_file(error)) stamps.push_back(file_stamp(it->path()));
    }
    std::sort(stamps.begin(), stamps.end());
    std::string text;
    for (const std::string& stamp : stamps)
        text += stamp + "\n";
    return text;
}

// vision.backend=auto: the oracle where the sequence has gt/masks, else what to do.
VisionBackend auto_backend(const StageContext& context) {
    const std::filesystem::path gt_masks = context.sequence.path() / "gt" / "masks";
    if (!std::filesystem::exists(gt_masks / "tracks.json")) {
        throw io::InputError(
            context.sequence.path(),
            "no 2D results: the sequence has no gt/masks for the oracle and no vision "
            "backend is configured; run SAM-Track (or any 2D segment-and-track model) and "
            "pass its output with --set vision.backend=import --set "
            "vision.import_path=DIR (see docs/vision.md)");
    }
    return VisionBackend::kOracle;
}

void run_oracle_backend(StageContext& context,
                        const VisionSettings& settings,
                        const Json& profiles,
                        const std::vector<vision::Prompt>& prompts,
                        const std::filesystem::path& masks_out) {
    const std::filesystem::path gt_masks = context.sequence.path() / "gt" / "masks";
    if (!profiles.contains(settings.profile)) {
        throw io::InputError("config", "vision.profile: unknown profile '" + settings.profile +
                                           "' (ideal, samtrack, harsh)");
    }
    vision::OracleConfig oracle;
    oracle.noise = noise_profile_from_json(profiles[settings.profile], settings.profile);
    oracle.seed = settings.seed;
    oracle.prompts = prompts;
    if (!std::filesystem::exists(gt_masks / "tracks.json")) {
        throw io::InputError(gt_masks / "tracks.json",
                             "missing: vision.backend=oracle needs the sequence's "
                             "ground-truth masks");
    }
    context.counts["backend_oracle"] = 1;
    context.counts["profile_" + settings.profile] = 1;
    run_oracle(context, oracle, masks_out);
}

void run_import_backend(StageContext& context,
                        const VisionSettings& settings,
                        const std::vector<vision::Prompt>& prompts,
                        const std::filesystem::path& masks_out) {
    const std::filesystem::path& dir = settings.import_path;
    if (dir.empty()) {
        throw io::InputError("config",
                             "vision.import_path: set it to the folder of 2D "
                             "results (zopp masks or SAM-Track output)");
    }
    if (!std::filesystem::is_directory(dir)) {
        throw io::InputError(dir, "not a folder (vision.import_path)");
    }
    ImportFormat format = settings.import_format;
    if (format == ImportFormat::kAuto)
        format = std::filesystem::exists(dir / "tracks.json") ? ImportFormat::kZopp
                                                              : ImportFormat::kSamTrack;
    context.counts["backend_import"] = 1;
    if (format == ImportFormat::kZopp) {
        context.counts["import_zopp"] = 1;
        import_zopp(context, dir, masks_out);
    } else {
        context.counts["import_samtrack"] = 1;
        import_samtrack(context, dir, prompts, masks_out);
    }
}

class VisionStage final : public Stage {
  public:
    [[nodiscard]] std::string_view name() const override { return "vision"; }
    [[nodiscard]] std::vector<std::string> config_sections() const override {
        return {"vision", "prompts"};
    }
    [[nodiscard]] Json default_config() const override {
        return {{"vision", vision_defaults()}, {"prompts", Json::object()}};
    }
    // The files read from outside the sequence: the imported folder or the model files.
    [[nodiscard]] std::string input_fingerprint(const Json& config) const override {
        if (!config.contains("vision")) return {};
        const Json& v = config["vision"];
        const std::string backend = v.value("backend", "auto");
        if (backend == "import") return folder_stamp(v.value("import_path", ""));
        if (backend == "torch")
            return file_stamp(v.value("detector", "")) + "\n" +
                   file_stamp(v.value("segmenter", ""));
        return {};
    }
    [[nodiscard]] std::vector<std::filesystem::path> outputs(
        const core::SequenceInfo& info) const override {
        std::vector<std::filesystem::path> files{"masks/vision_tracks.json"};
        for (const core::CameraSensor& camera : info.cameras)
            for (std::size_t f = 0; f < info.frame_count; ++f)
                files.push_back(io::instance_mask_path("masks", camera.name, f));
        return files;
    }

    void run(StageContext& context) const override {
        const Json defaults = vision_defaults();
        const Json section =
            context.config.contains("vision") ? context.config["vision"] : defaults;
        const VisionSettings settings = vision_settings_from(section);
        const std::filesystem::path masks_out = context.run_dir / "masks";
        const std::vector<vision::Prompt> prompts = prompts_from_config(context.config);
        context.counts["prompts"] = static_cast<double>(prompts.size());
        const VisionBackend used =
            settings.backend == VisionBackend::kAuto ? auto_backend(context) : settings.backend;
        if (used == VisionBackend::kOracle) {
            const Json& profiles =
                section.contains("profiles") ? section["profiles"] : defaults["profiles"];
            run_oracle_backend(context, settings, profiles, prompts, masks_out);
        } else if (used == VisionBackend::kImport) {
            run_import_backend(context, settings, prompts, masks_out);
        } else {
            run_torch_vision(context, torch_vision_config(section), prompts, masks_out);
        }
        const core::MaskTrackTable table =
            io::read_mask_tracks(masks_out / "vision_tracks.json", context.sequence.info());
        double tracks = 0;
        for (const auto& list : table.cameras)
            tracks += static_cast<double>(list.size());
        context.counts["tracks"] = tracks;
    }
};

}  // namespace

std::unique_ptr<Stage> make_vision_stage() {
    return std::make_unique<VisionStage>();
}

}  // namespace zopp::pipeline
