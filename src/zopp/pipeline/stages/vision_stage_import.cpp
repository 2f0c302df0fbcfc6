// SPDX-License-Identifier: MIT
// vision.backend=import: zopp's own masks layout or SAM-Track's output, checked and copied
// into the run folder.
#include <algorithm>
#include <cctype>
#include <cstdio>

#include "zopp/io/image_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/samtrack_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/stages/vision_stage_detail.hpp"
#include "zopp/vision/prompt_synonyms.hpp"

namespace zopp::pipeline::vision_detail {
namespace {

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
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

}  // namespace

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

namespace {

// Every folder in dir must be a camera of the sequence.
void check_camera_folders(const std::filesystem::path& dir, const core::SequenceInfo& info) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (!entry.is_directory()) continue;
        const std::string name = entry.path().filename().string();
        const bool known = std::any_of(info.cameras.begin(), info.cameras.end(),
                                       [&](const core::CameraSensor& s) { return s.name == name; });
        if (!known)
            throw io::InputError(entry.path(), "the sequence has no camera \"" + name + "\"");
    }
}

// No folder: no detections in that camera (SAM-Track found nothing there): empty masks.
void write_empty_camera(const core::SequenceInfo& info,
                        const core::CameraSensor& camera,
                        ProgressBar& progress,
                        const std::filesystem::path& masks_out) {
    for_frames_writing(info.frame_count, &progress, [&](std::size_t f) {
        const int w = camera.model.width_px();
        const int h = camera.model.height_px();
        const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
        write_frame_masks(masks_out, camera, f,
                          core::Image16{w, h, std::vector<std::uint16_t>(n, 0)},
                          core::Image8{w, h, 1, std::vector<std::uint8_t>(n, 0)});
    });
}

// The tracks of a camera's objects.json, their classes from their prompts.
std::vector<core::MaskTrack> samtrack_tracks(const std::filesystem::path& objects_path,
                                             const std::vector<vision::Prompt>& prompts) {
    std::vector<core::MaskTrack> tracks;
    for (const io::SamTrackObject& object : io::read_samtrack_objects(objects_path)) {
        core::MaskTrack track;
        track.id = object.id;
        track.class_id = class_of_prompt(prompts, object.prompt, objects_path);
        track.prompt = object.prompt;
        track.score = object.score;
        track.embedding = object.embedding;
        tracks.push_back(std::move(track));
    }
    return tracks;
}

// One frame's SAM-Track mask of camera c, checked, with its semantic mask (the tracks' classes:
// SAM-Track segments things only) into masks_out; seen[id] = 1 for the ids it shows.
void import_samtrack_frame(const std::filesystem::path& dir,
                           const core::SequenceInfo& info,
                           const core::MaskTrackTable& table,
                           std::size_t c,
                           std::size_t f,
                           std::vector<std::uint8_t>& seen,
                           const std::filesystem::path& masks_out) {
    const core::CameraSensor& camera = info.cameras[c];
    const std::filesystem::path path = io::samtrack_frame_path(dir, camera.name, f);
    if (!std::filesystem::exists(path))
        check_frame_files(dir / camera.name, info.frame_count, 5, path);
    core::Image16 ids = io::read_samtrack_mask(path);
    if (ids.width_px != camera.model.width_px() || ids.height_px != camera.model.height_px()) {
        throw io::InputError(path, std::to_string(ids.width_px) + "x" +
                                       std::to_string(ids.height_px) + " pixels, but camera " +
                                       camera.name + " is " +
                                       std::to_string(camera.model.width_px()) + "x" +
                                       std::to_string(camera.model.height_px()));
    }
    const std::filesystem::path objects_path = io::samtrack_objects_path(dir, camera.name);
    core::Image8 semantic{ids.width_px, ids.height_px, 1,
                          std::vector<std::uint8_t>(ids.pixels.size(), 0)};
    for (std::size_t p = 0; p < ids.pixels.size(); ++p) {
        if (ids.pixels[p] == 0) continue;
        const core::MaskTrack* track = table.find(c, ids.pixels[p]);
        if (!track) {
            throw io::InputError(path, "pixel id " + std::to_string(ids.pixels[p]) + " is not in " +
                                           objects_path.string());
        }
        seen[static_cast<std::size_t>(ids.pixels[p]) & 0xFFU] = 1;
        semantic.pixels[p] = static_cast<std::uint8_t>(track->class_id);
    }
    write_frame_masks(masks_out, camera, f, ids, semantic);
}

// An id of objects.json that no frame shows is no track: removed; returns how many.
std::size_t drop_unseen(std::vector<core::MaskTrack>& list,
                        const std::vector<std::vector<std::uint8_t>>& seen) {
    const auto before = list.size();
    list.erase(std::remove_if(list.begin(), list.end(),
                              [&](const core::MaskTrack& t) {
                                  return std::none_of(seen.begin(), seen.end(),
                                                      [&](const auto& s) { return s[t.id] != 0; });
                              }),
               list.end());
    return before - list.size();
}

}  // namespace

// Import of SAM-Track's output (DIR/<CAMERA>/NNNNN.png + objects.json).
void import_samtrack(StageContext& context,
                     const std::filesystem::path& dir,
                     const std::vector<vision::Prompt>& prompts,
                     const std::filesystem::path& masks_out) {
    const core::SequenceInfo& info = context.sequence.info();
    check_camera_folders(dir, info);
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    ProgressBar progress("vision", info.frame_count * info.cameras.size(), context.show_progress);
    double absent = 0;
    double dropped = 0;
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        const core::CameraSensor& camera = info.cameras[c];
        if (!std::filesystem::is_directory(dir / camera.name)) {
            std::fprintf(stderr, "note: %s: no folder, so camera %s has no 2D detections\n",
                         (dir / camera.name).c_str(), camera.name.c_str());
            ++absent;
            write_empty_camera(info, camera, progress, masks_out);
            continue;
        }
        const std::filesystem::path first = io::samtrack_frame_path(dir, camera.name, 0);
        check_frame_files(dir / camera.name, info.frame_count, 5,
                          std::filesystem::exists(first) ? std::filesystem::path() : first);
        table.cameras[c] = samtrack_tracks(io::samtrack_objects_path(dir, camera.name), prompts);
        std::vector<std::vector<std::uint8_t>> seen(info.frame_count,
                                                    std::vector<std::uint8_t>(256, 0));
        for_frames_writing(info.frame_count, &progress, [&](std::size_t f) {
            import_samtrack_frame(dir, info, table, c, f, seen[f], masks_out);
        });
        dropped += static_cast<double>(drop_unseen(table.cameras[c], seen));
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

}  // namespace zopp::pipeline::vision_detail
