// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/vision_stage.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <optional>
#include <set>

#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/samtrack_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/stages/vision_stage_torch.hpp"
#include "zopp/vision/prompt_synonyms.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

Json vision_defaults() {
    Json profiles = Json::object();
    for (const std::string_view name : vision::builtin_profile_names())
        profiles[std::string(name)] = noise_profile_to_json(*vision::builtin_profile(name));
    Json defaults = {{"backend", "auto"}, {"profile", "samtrack"},   {"seed", 1},
                     {"import_path", ""}, {"import_format", "auto"}, {"profiles", profiles}};
    defaults.update(torch_vision_defaults());
    return defaults;
}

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

// for_frames, with a failed write (a full disk, a folder removed under us) an InputError that
// names the file like every other error.
template <typename Job>
void for_frames_writing(std::size_t n, ProgressBar* progress, const Job& job) {
    for_frames(n, progress, [&](std::size_t f) {
        try {
            job(f);
        } catch (const std::filesystem::filesystem_error& error) {
            throw io::InputError(error.path1(), "cannot write: " + error.code().message());
        }
    });
}

void write_frame_masks(const std::filesystem::path& masks_dir,
                       const core::CameraSensor& camera,
                       std::size_t frame,
                       const core::Image16& instance,
                       const core::Image8& semantic) {
    io::write_png16(io::instance_mask_path(masks_dir, camera.name, frame), instance);
    if (!semantic.empty()) {
        io::write_image8(io::semantic_mask_path(masks_dir, camera.name, frame), semantic);
    }
}

// The oracle: an emulated SAM-Track run from gt/masks (paper 3.1.1; docs/vision.md).
void run_oracle(StageContext& context,
                const vision::OracleConfig& oracle,
                const std::filesystem::path& masks_out) {
    const core::SequenceInfo& info = context.sequence.info();
    const std::filesystem::path gt_masks = context.sequence.path() / "gt" / "masks";
    const core::MaskTrackTable gt_table = io::read_mask_tracks(gt_masks / "tracks.json", info);
    const std::size_t n = info.frame_count;
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    ProgressBar progress("vision", n * info.cameras.size(), context.show_progress);
    double id_switches = 0;
    double confused = 0;
    // The truth's ids are global ids (one id space); the class is per object.
    std::set<std::pair<std::uint32_t, core::ClassId>> classes;
    for (const auto& list : gt_table.cameras)
        for (const core::MaskTrack& t : list)
            classes.insert({t.global_id != 0 ? t.global_id : t.id, t.class_id});
    // Per camera two passes over the truth's masks (vision::CameraOracle): what each frame
    // shows, the tracker, then each frame's masks, read again: memory is objects, not pixels.
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        for (const core::MaskTrack& t : gt_table.cameras[c])
            if (t.global_id != t.id && t.global_id != 0)
                throw io::InputError(gt_masks / "tracks.json",
                                     "ground-truth masks must use global ids as pixel values");
        vision::CameraOracle camera(oracle, c, n, {classes.begin(), classes.end()});
        for_frames_writing(n, nullptr, [&](std::size_t f) {
            camera.observe(f, io::read_camera_masks(gt_masks, info, c, f, &gt_table).instance);
        });
        camera.track();
        for_frames_writing(n, &progress, [&](std::size_t f) {
            const io::CameraMasks masks = io::read_camera_masks(gt_masks, info, c, f, &gt_table);
            core::Image16 instance;
            core::Image8 semantic;
            camera.render(f, masks.instance, &masks.semantic, instance, semantic);
            write_frame_masks(masks_out, info.cameras[c], f, instance, semantic);
        });
        vision::CameraOracle::Table result = camera.table();
        id_switches += static_cast<double>(result.id_switches);
        confused += static_cast<double>(result.confused_tracks);
        table.cameras[c] = std::move(result.tracks);
    }
    progress.finish();
    context.counts["oracle_id_switches"] = id_switches;
    context.counts["oracle_confused_tracks"] = confused;
    io::write_mask_tracks(masks_out / "vision_tracks.json", info, table);
}

// The class of a prompt: the configured prompts, then the taxonomy's names.
core::ClassId class_of_prompt(const std::vector<vision::Prompt>& prompts,
                              const std::string& prompt,
                              const std::filesystem::path& file) {
    for (const vision::Prompt& p : prompts)
        if (lower(p.text) == lower(prompt)) return p.class_id;
    const std::string normal = vision::normalise_prompt(prompt);
    for (const vision::Prompt& p : prompts)
        if (vision::normalise_prompt(p.text) == normal) return p.class_id;
    // Taxonomy names and dataset synonyms ("traffic_cone", "a pedestrian", "person").
    if (const auto id = vision::class_of_phrase(prompt); id && core::is_thing(*id)) return *id;
    throw io::InputError(file, "prompt \"" + prompt +
                                   "\" maps to no class: add it to the config's prompts: "
                                   "(prompt: class)");
}

// The PNG names in a folder (the semantic ones excluded), sorted.
std::vector<std::string> png_names(const std::filesystem::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        if (entry.path().extension() == ".png" && name.find("_semantic") == std::string::npos)
            names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return names;
}

// Masks are paired with frames by index: a folder holding more frames than the sequence (a
// 12 Hz SAM-Track video for 2 Hz keyframes) or named otherwise is refused, saying what it holds.
void check_frame_files(const std::filesystem::path& folder,
                       std::size_t frame_count,
                       std::size_t digits,
                       const std::filesystem::path& first_missing) {
    const std::vector<std::string> names = png_names(folder);
    std::size_t beyond = 0;
    std::size_t last = 0;
    for (const std::string& name : names) {
        const std::string stem = name.substr(0, name.size() - 4);
        if (stem.size() != digits ||
            !std::all_of(stem.begin(), stem.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
            continue;
        const std::size_t index = std::stoul(stem);
        if (index >= frame_count) {
            ++beyond;
            last = std::max(last, index);
        }
    }
    if (beyond) {
        throw io::InputError(folder, "holds " + std::to_string(beyond) +
                                         " mask(s) beyond the sequence's " +
                                         std::to_string(frame_count) + " frames (up to index " +
                                         std::to_string(last) +
                                         "): masks are paired with frames by index, so run the "
                                         "2D model on the sequence's own frames (frames/NNNNNN/"
                                         "<CAMERA>.*), not on a video of another rate");
    }
    if (first_missing.empty()) return;
    std::string found = std::to_string(names.size()) + " PNG(s)";
    if (!names.empty()) found += " named " + names.front() + " .. " + names.back();
    throw io::InputError(first_missing, "missing; the folder holds " + found + ", expected " +
                                            first_missing.filename().string() + " .. (" +
                                            std::to_string(digits) +
                                            " digits, from 0, one per frame)");
}

// Import of zopp's own masks layout (DIR/tracks.json + DIR/<CAMERA>/NNNNNN.png).
void import_zopp(StageContext& context,
                 const std::filesystem::path& dir,
                 const std::filesystem::path& masks_out) {
    const core::SequenceInfo& info = context.sequence.info();
    const core::MaskTrackTable table = io::read_mask_tracks(dir / "tracks.json", info);
    for (const core::CameraSensor& camera : info.cameras)
        if (std::filesystem::is_directory(dir / camera.name))
            check_frame_files(dir / camera.name, info.frame_count, 6, {});
    ProgressBar progress("vision", info.frame_count * info.cameras.size(), context.show_progress);
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        for_frames_writing(info.frame_count, &progress, [&](std::size_t f) {
            const io::CameraMasks masks = io::read_camera_masks(dir, info, c, f, &table);
            write_frame_masks(masks_out, info.cameras[c], f, masks.instance, masks.semantic);
        });
    }
    progress.finish();
    io::write_mask_tracks(masks_out / "vision_tracks.json", info, table);
}

// Import of SAM-Track's output (DIR/<CAMERA>/NNNNN.png + objects.json).
void import_samtrack(StageContext& context,
                     const std::filesystem::path& dir,
                     const std::vector<vision::Prompt>& prompts,
                     const std::filesystem::path& masks_out) {
    const core::SequenceInfo& info = context.sequence.info();
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (!entry.is_directory()) continue;
        const std::string name = entry.path().filename().string();
        const bool known = std::any_of(info.cameras.begin(), info.cameras.end(),
                                       [&](const core::CameraSensor& s) { return s.name == name; });
        if (!known)
            throw io::InputError(entry.path(), "the sequence has no camera \"" + name + "\"");
    }
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    ProgressBar progress("vision", info.frame_count * info.cameras.size(), context.show_progress);
    double absent = 0;
    double dropped = 0;
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        const core::CameraSensor& camera = info.cameras[c];
        if (!std::filesystem::is_directory(dir / camera.name)) {
            // No folder: no detections in that camera (SAM-Track found nothing there).
            std::fprintf(stderr, "note: %s: no folder, so camera %s has no 2D detections\n",
                         (dir / camera.name).c_str(), camera.name.c_str());
            ++absent;
            for_frames_writing(info.frame_count, &progress, [&](std::size_t f) {
                const int w = camera.model.width_px();
                const int h = camera.model.height_px();
                const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
                write_frame_masks(masks_out, camera, f,
                                  core::Image16{w, h, std::vector<std::uint16_t>(n, 0)},
                                  core::Image8{w, h, 1, std::vector<std::uint8_t>(n, 0)});
            });
            continue;
        }
        const std::filesystem::path first = io::samtrack_frame_path(dir, camera.name, 0);
        check_frame_files(dir / camera.name, info.frame_count, 5,
                          std::filesystem::exists(first) ? std::filesystem::path() : first);
        const std::filesystem::path objects_path = io::samtrack_objects_path(dir, camera.name);
        for (const io::SamTrackObject& object : io::read_samtrack_objects(objects_path)) {
            core::MaskTrack track;
            track.id = object.id;
            track.class_id = class_of_prompt(prompts, object.prompt, objects_path);
            track.prompt = object.prompt;
            track.score = object.score;
            track.embedding = object.embedding;
            table.cameras[c].push_back(std::move(track));
        }
        std::vector<std::vector<std::uint8_t>> seen(info.frame_count,
                                                    std::vector<std::uint8_t>(256, 0));
        for_frames_writing(info.frame_count, &progress, [&](std::size_t f) {
            const std::filesystem::path path = io::samtrack_frame_path(dir, camera.name, f);
            if (!std::filesystem::exists(path))
                check_frame_files(dir / camera.name, info.frame_count, 5, path);
            core::Image16 ids = io::read_samtrack_mask(path);
            if (ids.width_px != camera.model.width_px() ||
                ids.height_px != camera.model.height_px()) {
                throw io::InputError(path, std::to_string(ids.width_px) + "x" +
                                               std::to_string(ids.height_px) +
                                               " pixels, but camera " + camera.name + " is " +
                                               std::to_string(camera.model.width_px()) + "x" +
                                               std::to_string(camera.model.height_px()));
            }
            core::Image8 semantic{ids.width_px, ids.height_px, 1,
                                  std::vector<std::uint8_t>(ids.pixels.size(), 0)};
            for (std::size_t p = 0; p < ids.pixels.size(); ++p) {
                if (ids.pixels[p] == 0) continue;
                const core::MaskTrack* track = table.find(c, ids.pixels[p]);
                if (!track) {
                    throw io::InputError(path, "pixel id " + std::to_string(ids.pixels[p]) +
                                                   " is not in " + objects_path.string());
                }
                seen[f][static_cast<std::size_t>(ids.pixels[p]) & 0xFFU] = 1;
                // SAM-Track segments things only: the semantic mask is the tracks' classes.
                semantic.pixels[p] = static_cast<std::uint8_t>(track->class_id);
            }
            write_frame_masks(masks_out, camera, f, ids, semantic);
        });
        // An id of objects.json that no frame shows is no track.
        std::vector<core::MaskTrack>& list = table.cameras[c];
        const auto before = list.size();
        list.erase(std::remove_if(list.begin(), list.end(),
                                  [&](const core::MaskTrack& t) {
                                      return std::none_of(
                                          seen.begin(), seen.end(),
                                          [&](const auto& s) { return s[t.id] != 0; });
                                  }),
                   list.end());
        dropped += static_cast<double>(before - list.size());
    }
    progress.finish();
    if (absent == static_cast<double>(info.cameras.size())) {
        throw io::InputError(dir, "holds no folder for any camera of the sequence (" +
                                      info.cameras.front().name + ", ...): not SAM-Track output");
    }
    context.counts["import_cameras_absent"] = absent;
    context.counts["import_ids_without_pixels"] = dropped;
    io::write_mask_tracks(masks_out / "vision_tracks.json", info, table);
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
        auto get = [&](const char* key) {
            return section.contains(key) ? section[key] : defaults[key];
        };
        const std::string backend = get("backend").get<std::string>();
        const std::filesystem::path masks_out = context.run_dir / "masks";
        const std::filesystem::path gt_masks = context.sequence.path() / "gt" / "masks";
        const std::vector<vision::Prompt> prompts = prompts_from_config(context.config);
        context.counts["prompts"] = static_cast<double>(prompts.size());
        std::string used = backend;
        if (backend == "auto") {
            if (!std::filesystem::exists(gt_masks / "tracks.json")) {
                throw io::InputError(
                    context.sequence.path(),
                    "no 2D results: the sequence has no gt/masks for the oracle and no vision "
                    "backend is configured; run SAM-Track (or any 2D segment-and-track model) and "
                    "pass its output with --set vision.backend=import --set "
                    "vision.import_path=DIR (see docs/vision.md)");
            }
            used = "oracle";
        }
        if (used == "oracle") {
            const std::string profile_name = get("profile").get<std::string>();
            const Json profiles = get("profiles");
            if (!profiles.contains(profile_name)) {
                throw io::InputError("config", "vision.profile: unknown profile '" + profile_name +
                                                   "' (ideal, samtrack, harsh)");
            }
            vision::OracleConfig oracle;
            oracle.noise = noise_profile_from_json(profiles[profile_name]);
            oracle.seed = get("seed").get<std::uint64_t>();
            oracle.prompts = prompts;
            if (!std::filesystem::exists(gt_masks / "tracks.json")) {
                throw io::InputError(gt_masks / "tracks.json",
                                     "missing: vision.backend=oracle needs the sequence's "
                                     "ground-truth masks");
            }
            context.counts["backend_oracle"] = 1;
            context.counts["profile_" + profile_name] = 1;
            run_oracle(context, oracle, masks_out);
        } else if (used == "import") {
            const std::filesystem::path dir = get("import_path").get<std::string>();
            if (dir.empty()) {
                throw io::InputError("config",
                                     "vision.import_path: set it to the folder of 2D "
                                     "results (zopp masks or SAM-Track output)");
            }
            if (!std::filesystem::is_directory(dir)) {
                throw io::InputError(dir, "not a folder (vision.import_path)");
            }
            std::string format = get("import_format").get<std::string>();
            if (format == "auto")
                format = std::filesystem::exists(dir / "tracks.json") ? "zopp" : "samtrack";
            context.counts["backend_import"] = 1;
            if (format == "zopp") {
                context.counts["import_zopp"] = 1;
                import_zopp(context, dir, masks_out);
            } else if (format == "samtrack") {
                context.counts["import_samtrack"] = 1;
                import_samtrack(context, dir, prompts, masks_out);
            } else {
                throw io::InputError("config", "vision.import_format: unknown format '" + format +
                                                   "' (auto, zopp, samtrack)");
            }
        } else if (used == "torch") {
            run_torch_vision(context, torch_vision_config(section), prompts, masks_out);
        } else {
            throw io::InputError("config", "vision.backend: unknown backend '" + backend +
                                               "' (auto, oracle, import, torch)");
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
    return {{"min_height", p.min_height},
            {"full_height", p.full_height},
            {"detect_max", p.detect_max},
            {"min_area", p.min_area},
            {"memory_frames", p.memory_frames},
            {"sam_gap_frames", p.sam_gap_frames},
            {"lose_small", p.lose_small},
            {"lose_base", p.lose_base},
            {"id_switch", p.id_switch},
            {"boundary_flip", p.boundary_flip},
            {"dilate", p.dilate},
            {"erode", p.erode},
            {"class_confusion", p.class_confusion},
            {"embedding_dim", p.embedding_dim},
            {"class_share", p.class_share},
            {"track_noise", p.track_noise}};
}

vision::NoiseProfile noise_profile_from_json(const Json& j) {
    vision::NoiseProfile p;
    p.min_height = j.at("min_height").get<double>();
    p.full_height = j.at("full_height").get<double>();
    p.detect_max = j.at("detect_max").get<double>();
    p.min_area = j.at("min_area").get<double>();
    p.memory_frames = j.at("memory_frames").get<int>();
    p.sam_gap_frames = j.at("sam_gap_frames").get<int>();
    p.lose_small = j.at("lose_small").get<double>();
    p.lose_base = j.at("lose_base").get<double>();
    p.id_switch = j.at("id_switch").get<double>();
    p.boundary_flip = j.at("boundary_flip").get<double>();
    p.dilate = j.at("dilate").get<double>();
    p.erode = j.at("erode").get<double>();
    p.class_confusion = j.at("class_confusion").get<double>();
    p.embedding_dim = j.at("embedding_dim").get<int>();
    p.class_share = j.at("class_share").get<double>();
    p.track_noise = j.at("track_noise").get<double>();
    return p;
}

std::unique_ptr<Stage> make_vision_stage() {
    return std::make_unique<VisionStage>();
}

}  // namespace zopp::pipeline
