// SPDX-License-Identifier: MIT
#include "zopp/view/view_html.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "zopp/core/taxonomy.hpp"
#include "zopp/render/palette.hpp"
#include "zopp/render/svg_chart.hpp"
#include "zopp/view/base64.hpp"
#include "zopp/view/view_assets.hpp"

namespace zopp::view {
namespace {

using Json = nlohmann::json;

// v to a multiple of step (a power of ten below 1), as the shortest decimal: dividing by the
// exact integer 1 / step gives the double nearest that decimal, which JSON prints short.
double round_to(double v, double step) {
    const double per_unit = std::round(1.0 / step);
    return std::round(v * per_unit) / per_unit;
}

std::string_view asset(std::string_view name) {
    for (const EmbeddedFile& file : kViewAssets)
        if (file.name == name) return file.text;
    throw std::logic_error("zopp view: asset missing from the build: " + std::string(name));
}

// JSON for a <script type="application/json"> block: '<' appears in JSON only inside strings,
// where \u003c is the same character, so no data can end the element early.
std::string json_block(const Json& j) {
    std::string out;
    for (const char c : j.dump()) {
        if (c == '<')
            out += "\\u003c";
        else
            out += c;
    }
    return out;
}

Json classes_json() {
    Json classes = Json::array();
    std::vector<core::ClassId> ids{core::ClassId::kUnlabeled};
    for (const core::ClassId id : core::labeled_classes())
        ids.push_back(id);
    for (const core::ClassId id : ids) {
        const render::Rgb c = render::class_color(id);
        classes.push_back({{"id", static_cast<int>(id)},
                           {"name", std::string(core::class_name(id))},
                           {"thing", core::is_thing(id)},
                           {"color", {c[0], c[1], c[2]}}});
    }
    return classes;
}

// The scene frame: the world frame moved so the first frame's vehicle is at the origin (WebGL
// draws in float32, and world coordinates can be kilometres).
core::SE3 scene_from_world(const ViewScene& scene) {
    if (scene.frames.empty()) return {};
    return core::SE3::from_yaw(0.0, -scene.frames.front().T_world_vehicle.translation());
}

Json pose_json(const core::SE3& T_scene_vehicle) {
    Json pose = Json::array();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            pose.push_back(round_to(T_scene_vehicle.rotation()(r, c), 1e-6));
        pose.push_back(round_to(T_scene_vehicle.translation()(r), 1e-3));
    }
    return pose;
}

Json tracks_json(const ViewScene& scene, const core::SE3& T_scene_world) {
    std::vector<Json> tracks;
    for (const ViewTrack& t : scene.tracks) {
        tracks.push_back(
            {{"id", t.id},
             {"cls", static_cast<int>(t.class_id)},
             {"motion", t.motion == core::MotionState::kDynamic ? "dynamic" : "static"},
             {"truth", t.truth},
             {"f", Json::array()},
             {"c", Json::array()},
             {"s", Json::array()},
             {"sc", Json::array()}});
    }
    // Track histories in frame order: where each box was (scene frame), its size and score.
    for (std::size_t f = 0; f < scene.frames.size(); ++f) {
        const ViewFrame& frame = scene.frames[f];
        const core::SE3 T_scene_vehicle = T_scene_world * frame.T_world_vehicle;
        for (const ViewBox& b : frame.boxes) {
            Json& t = tracks[b.track];
            const Eigen::Vector3d c = T_scene_vehicle * b.box.box.center;
            t["f"].push_back(f);
            for (int a = 0; a < 3; ++a) {
                t["c"].push_back(round_to(c(a), 0.01));
                t["s"].push_back(round_to(b.box.box.size(a), 0.01));
            }
            t["sc"].push_back(round_to(b.box.score, 0.001));
        }
    }
    return tracks;
}

Json meta_json(const ViewScene& scene) {
    const core::SE3 T_scene_world = scene_from_world(scene);
    Json cameras = Json::array();
    for (const ViewCamera& c : scene.cameras)
        cameras.push_back({{"name", c.name}, {"width", c.width_px}, {"height", c.height_px}});
    Json frames = Json::array();
    for (const ViewFrame& frame : scene.frames) {
        std::size_t run_boxes = 0;
        for (const ViewBox& b : frame.boxes)
            run_boxes += scene.tracks[b.track].truth ? 0U : 1U;
        frames.push_back({{"index", frame.index},
                          {"t", round_to(frame.timestamp_s, 1e-6)},
                          {"pose", pose_json(T_scene_world * frame.T_world_vehicle)},
                          {"n", frame.points.count},
                          {"total", frame.points.total},
                          {"boxes", run_boxes},
                          {"truth_boxes", frame.boxes.size() - run_boxes}});
    }
    return {{"format", "zopp-view/1"},
            {"sequence", scene.sequence_name},
            {"run", scene.run_name},
            {"rate_hz", scene.frame_rate_hz},
            {"label_source", scene.label_source},
            {"caps",
             {{"max_points_per_frame", scene.config.max_points_per_frame},
              {"image_width_px", scene.config.image_width_px},
              {"jpeg_quality", scene.config.jpeg_quality}}},
            {"classes", classes_json()},
            {"cameras", cameras},
            {"tracks", tracks_json(scene, T_scene_world)},
            {"frames", frames}};
}

Json boxes_json(const ViewFrame& frame) {
    Json boxes = Json::array();
    for (const ViewBox& b : frame.boxes) {
        const core::Box3& box = b.box.box;
        Json projections = Json::object();
        for (std::size_t c = 0; c < b.camera_segments.size(); ++c)
            if (!b.camera_segments[c].empty())
                projections[std::to_string(c)] = b.camera_segments[c];
        boxes.push_back({{"t", b.track},
                         {"c",
                          {round_to(box.center.x(), 0.001), round_to(box.center.y(), 0.001),
                           round_to(box.center.z(), 0.001)}},
                         {"s",
                          {round_to(box.size.x(), 0.001), round_to(box.size.y(), 0.001),
                           round_to(box.size.z(), 0.001)}},
                         {"h", round_to(box.heading_rad, 1e-4)},
                         {"sc", round_to(b.box.score, 1e-4)},
                         {"n", b.box.num_points},
                         {"p", projections}});
    }
    return boxes;
}

// The per-frame blocks, after the viewer script: the page reads one when it first shows that
// frame, and draws its start frame as soon as the parser has reached that frame's blocks.
std::string frame_blocks(const ViewScene& scene) {
    std::string out;
    for (std::size_t f = 0; f < scene.frames.size(); ++f) {
        const ViewFrame& frame = scene.frames[f];
        const std::string id = std::to_string(f);
        out += "<script type=\"application/octet-stream\" id=\"zp" + id + "\">" +
               base64_encode(frame.points.bytes) + "</script>\n";
        out += "<script type=\"application/json\" id=\"zb" + id + "\">" +
               json_block(boxes_json(frame)) + "</script>\n";
        for (std::size_t c = 0; c < frame.camera_jpeg.size(); ++c) {
            if (frame.camera_jpeg[c].empty()) continue;
            out += "<script type=\"application/octet-stream\" id=\"zi" + id + "_" +
                   std::to_string(c) + "\">" + base64_encode(frame.camera_jpeg[c]) + "</script>\n";
        }
        // The viewer (above the blocks) learns that this frame's blocks are in.
        out += "<script>zoppFrameParsed(" + id + ")</script>\n";
    }
    return out;
}

// Replaces each "@@KEY@@" of the template by its value, in one pass, so that a value is never
// searched for further keys.
std::string fill_template(std::string_view page,
                          const std::vector<std::pair<std::string, std::string>>& values) {
    std::string out;
    std::size_t at = 0;
    while (true) {
        const std::size_t open = page.find("@@", at);
        if (open == std::string_view::npos) break;
        const std::size_t close = page.find("@@", open + 2);
        if (close == std::string_view::npos) break;
        const std::string_view key = page.substr(open + 2, close - open - 2);
        const auto found = std::find_if(values.begin(), values.end(),
                                        [&](const auto& kv) { return kv.first == key; });
        if (found == values.end())
            throw std::logic_error("zopp view: unknown template key " + std::string(key));
        out += page.substr(at, open - at);
        out += found->second;
        at = close + 2;
    }
    out += page.substr(at);
    return out;
}

}  // namespace

std::string html_escape(std::string_view text) {
    return render::xml_escape(text);  // the same five characters as the report's charts
}

std::string script_escape(std::string_view text) {
    auto starts = [&](std::size_t i, std::string_view what) {
        if (i + what.size() > text.size()) return false;
        for (std::size_t k = 0; k < what.size(); ++k)
            if (std::tolower(static_cast<unsigned char>(text[i + k])) != what[k]) return false;
        return true;
    };
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        out += text[i];
        if (starts(i, "</script") || starts(i, "<!--")) out += '\\';
    }
    return out;
}

std::string view_html(const ViewScene& scene, const ScriptLibraries& libraries) {
    const std::string title =
        scene.sequence_name + (scene.run_name.empty() ? "" : " — " + scene.run_name);
    return fill_template(asset("viewer_page"),
                         {{"TITLE", html_escape("zopp view: " + title)},
                          {"STYLE", std::string(asset("viewer_style"))},
                          {"THREE", script_escape(libraries.three_js)},
                          {"ORBIT", script_escape(libraries.orbit_controls_js)},
                          {"META", json_block(meta_json(scene))},
                          {"FRAMES", frame_blocks(scene)},
                          {"VIEWER", script_escape(asset("viewer"))}});
}

}  // namespace zopp::view
