// SPDX-License-Identifier: MIT
#include "zopp/io/boxes_io.hpp"

#include <set>
#include <string>

#include "zopp/core/angle.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp::io {
namespace {

core::TrackBox read_box(const JsonField& field, std::optional<std::size_t> frame_count) {
    core::TrackBox box;
    box.frame = field["frame"].unsigned_integer();
    if (frame_count && box.frame >= *frame_count) {
        field["frame"].fail("frame " + std::to_string(box.frame) + " beyond the sequence's " +
                            std::to_string(*frame_count) + " frames");
    }
    box.box.center = field["center"].vector3();
    box.box.size = field["size"].vector3();
    if (!(box.box.size.array() > 0.0).all())
        field["size"].fail("length, width, height must be > 0");
    box.box.heading_rad = core::wrap_angle_rad(field["heading"].number());
    box.score = field["score"].number();
    if (box.score < 0.0 || box.score > 1.0) field["score"].fail("expected a score in [0, 1]");
    box.num_points = static_cast<std::uint32_t>(field["num_points"].unsigned_integer(UINT32_MAX));
    if (const auto difficulty = field.optional("difficulty")) {
        box.difficulty = static_cast<std::uint8_t>(difficulty->unsigned_integer(2));
        if (box.difficulty == 0) difficulty->fail("expected 1 or 2");
    }
    if (const auto axis = field.optional("axis")) {
        core::AxisScores a;
        a.cost_chosen = (*axis)["cost_chosen"].number();
        a.cost_other = (*axis)["cost_other"].number();
        a.longer_is_length = (*axis)["longer_is_length"].boolean();
        a.hidden_tie_break = (*axis)["hidden_tie_break"].boolean();
        box.axis = a;
    }
    return box;
}

}  // namespace

std::string_view motion_name(core::MotionState motion) {
    return motion == core::MotionState::kDynamic ? "dynamic" : "static";
}

std::vector<core::Track> read_boxes(const std::filesystem::path& path,
                                    std::optional<std::size_t> frame_count) {
    const Json document = load_json_file(path, kBoxesFormat);
    const JsonField tracks_field = root_field(path, document)["tracks"];
    std::vector<core::Track> tracks;
    std::set<std::uint32_t> ids;
    for (std::size_t t = 0; t < tracks_field.array_size(); ++t) {
        const JsonField field = tracks_field.at(t);
        core::Track track;
        track.id = static_cast<std::uint32_t>(field["id"].unsigned_integer(UINT32_MAX));
        if (track.id == 0) field["id"].fail("track ids start at 1 (0 means no instance)");
        if (!ids.insert(track.id).second)
            field["id"].fail("id " + std::to_string(track.id) + " used twice");
        const std::string class_name = field["class"].string();
        const auto class_id = core::class_from_name(class_name);
        if (!class_id || !core::is_thing(*class_id)) {
            field["class"].fail("\"" + class_name + "\" is not a thing class of the taxonomy");
        }
        track.class_id = *class_id;
        const std::string motion = field["motion"].string();
        if (motion != "static" && motion != "dynamic") {
            field["motion"].fail("expected \"static\" or \"dynamic\", got \"" + motion + "\"");
        }
        track.motion =
            motion == "dynamic" ? core::MotionState::kDynamic : core::MotionState::kStatic;
        const JsonField boxes = field["boxes"];
        for (std::size_t b = 0; b < boxes.array_size(); ++b) {
            core::TrackBox box = read_box(boxes.at(b), frame_count);
            if (!track.boxes.empty() && box.frame <= track.boxes.back().frame) {
                boxes.at(b)["frame"].fail("frames of a track must be strictly increasing");
            }
            track.boxes.push_back(box);
        }
        tracks.push_back(std::move(track));
    }
    return tracks;
}

void write_boxes(const std::filesystem::path& path, const std::vector<core::Track>& tracks) {
    Json tracks_json = Json::array();
    for (const core::Track& track : tracks) {
        Json boxes = Json::array();
        for (const core::TrackBox& box : track.boxes) {
            const Eigen::Vector3d& c = box.box.center;
            const Eigen::Vector3d& s = box.box.size;
            Json entry = {{"frame", box.frame},
                          {"center", {c.x(), c.y(), c.z()}},
                          {"size", {s.x(), s.y(), s.z()}},
                          {"heading", box.box.heading_rad},
                          {"score", box.score},
                          {"num_points", box.num_points}};
            if (box.difficulty != 0) entry["difficulty"] = box.difficulty;
            if (box.axis)
                entry["axis"] = {{"cost_chosen", box.axis->cost_chosen},
                                 {"cost_other", box.axis->cost_other},
                                 {"longer_is_length", box.axis->longer_is_length},
                                 {"hidden_tie_break", box.axis->hidden_tie_break}};
            boxes.push_back(std::move(entry));
        }
        tracks_json.push_back({{"id", track.id},
                               {"class", std::string(core::class_name(track.class_id))},
                               {"motion", std::string(motion_name(track.motion))},
                               {"boxes", std::move(boxes)}});
    }
    write_json_atomic(path, {{"format", kBoxesFormat}, {"tracks", std::move(tracks_json)}});
}

}  // namespace zopp::io
