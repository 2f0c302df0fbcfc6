// SPDX-License-Identifier: MIT
#include "zopp/io/mask_tracks_io.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io {
namespace {

core::MaskTrack read_track(const JsonField& field) {
    core::MaskTrack track;
    const std::uint64_t id = field["id"].unsigned_integer(65535);
    if (id == 0) field["id"].fail("mask ids start at 1 (0 is background)");
    track.id = static_cast<std::uint16_t>(id);
    const std::string class_name = field["class"].string();
    const auto class_id = core::class_from_name(class_name);
    if (!class_id || *class_id == core::ClassId::kUnlabeled) {
        field["class"].fail("\"" + class_name + "\" is not a class of the taxonomy");
    }
    track.class_id = *class_id;
    track.prompt = field["prompt"].string();
    track.score = field["score"].number();
    if (track.score < 0.0 || track.score > 1.0) field["score"].fail("expected a score in [0, 1]");
    track.global_id = static_cast<std::uint32_t>(field["global_id"].unsigned_integer(UINT32_MAX));
    if (const auto embedding = field.optional("embedding")) {
        const std::vector<double> values = embedding->numbers(embedding->array_size());
        track.embedding.assign(values.begin(), values.end());
    }
    return track;
}

}  // namespace

core::MaskTrackTable read_mask_tracks(const std::filesystem::path& path,
                                      const core::SequenceInfo& info) {
    const Json document = load_json_file(path, kMaskTracksFormat);
    const JsonField cameras = root_field(path, document)["cameras"];
    if (!cameras.json().is_object()) cameras.fail("expected an object of cameras");
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    for (const auto& item : cameras.json().items()) {
        // A named copy, not a structured binding: clang before 16 cannot capture one in a lambda.
        const std::string name = item.key();
        const auto camera =
            std::find_if(info.cameras.begin(), info.cameras.end(),
                         [&](const core::CameraSensor& sensor) { return sensor.name == name; });
        if (camera == info.cameras.end()) {
            cameras[name].fail("the sequence has no camera \"" + name + "\"");
        }
        const JsonField tracks = cameras[name];
        std::vector<core::MaskTrack>& out =
            table.cameras[static_cast<std::size_t>(camera - info.cameras.begin())];
        std::set<std::uint16_t> ids;
        for (std::size_t t = 0; t < tracks.array_size(); ++t) {
            core::MaskTrack track = read_track(tracks.at(t));
            if (!ids.insert(track.id).second) {
                tracks.at(t)["id"].fail("id " + std::to_string(track.id) + " used twice");
            }
            out.push_back(std::move(track));
        }
        std::sort(out.begin(), out.end(),
                  [](const core::MaskTrack& a, const core::MaskTrack& b) { return a.id < b.id; });
    }
    return table;
}

void write_mask_tracks(const std::filesystem::path& path,
                       const core::SequenceInfo& info,
                       const core::MaskTrackTable& table) {
    Json cameras = Json::object();
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        Json list = Json::array();
        if (c < table.cameras.size()) {
            for (const core::MaskTrack& track : table.cameras[c]) {
                Json entry = {{"id", track.id},
                              {"class", std::string(core::class_name(track.class_id))},
                              {"prompt", track.prompt},
                              {"score", track.score},
                              {"global_id", track.global_id}};
                if (!track.embedding.empty()) entry["embedding"] = track.embedding;
                list.push_back(std::move(entry));
            }
        }
        cameras[info.cameras[c].name] = std::move(list);
    }
    write_json_atomic(path, {{"format", kMaskTracksFormat}, {"cameras", std::move(cameras)}});
}

std::filesystem::path instance_mask_path(const std::filesystem::path& masks_dir,
                                         std::string_view camera,
                                         std::size_t frame) {
    return masks_dir / std::string(camera) / (frame_stem(frame) + ".png");
}

std::filesystem::path semantic_mask_path(const std::filesystem::path& masks_dir,
                                         std::string_view camera,
                                         std::size_t frame) {
    return masks_dir / std::string(camera) / (frame_stem(frame) + "_semantic.png");
}

CameraMasks read_camera_masks(const std::filesystem::path& masks_dir,
                              const core::SequenceInfo& info,
                              std::size_t camera,
                              std::size_t frame,
                              const core::MaskTrackTable* table) {
    const core::CameraSensor& sensor = info.cameras.at(camera);
    const int width = sensor.model.width_px();
    const int height = sensor.model.height_px();
    auto check_size = [&](const std::filesystem::path& path, int w, int h) {
        if (w != width || h != height) {
            throw InputError(path, std::to_string(w) + "x" + std::to_string(h) +
                                       " pixels, but camera " + sensor.name + " is " +
                                       std::to_string(width) + "x" + std::to_string(height) +
                                       " (masks of another sequence?)");
        }
    };
    CameraMasks masks;
    const std::filesystem::path instance_path = instance_mask_path(masks_dir, sensor.name, frame);
    masks.instance = read_png16(instance_path);
    check_size(instance_path, masks.instance.width_px, masks.instance.height_px);
    if (table) {
        std::uint16_t last_checked = 0;
        for (const std::uint16_t id : masks.instance.pixels) {
            if (id == 0 || id == last_checked) continue;
            if (!table->find(camera, id)) {
                throw InputError(instance_path, "pixel id " + std::to_string(id) +
                                                    " has no entry for camera " + sensor.name +
                                                    " in tracks.json");
            }
            last_checked = id;
        }
    }
    const std::filesystem::path semantic_path = semantic_mask_path(masks_dir, sensor.name, frame);
    if (std::filesystem::exists(semantic_path)) {
        masks.semantic = read_image8(semantic_path, /*grey=*/true);
        check_size(semantic_path, masks.semantic.width_px, masks.semantic.height_px);
        for (const std::uint8_t value : masks.semantic.pixels) {
            if (value >= core::kNumClasses) {
                throw InputError(semantic_path, "pixel value " + std::to_string(value) +
                                                    " is not a class id (0.." +
                                                    std::to_string(core::kNumClasses - 1) + ")");
            }
        }
    }
    return masks;
}

}  // namespace zopp::io
