// SPDX-License-Identifier: MIT
#include "zopp/commands/render_run.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "zopp/commands/evaluate.hpp"
#include "zopp/commands/report_charts.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/run_record.hpp"
#include "zopp/pipeline/stages.hpp"
#include "zopp/render/bev_view.hpp"
#include "zopp/render/camera_view.hpp"
#include "zopp/render/image_convert.hpp"
#include "zopp/render/occupancy_view.hpp"
#include "zopp/render/svg_chart.hpp"

namespace zopp::commands {

using pipeline::check_run_matches_sequence;
using pipeline::for_frames;
using pipeline::make_stages;
using pipeline::ProgressBar;
using pipeline::read_run_record;
using pipeline::Stage;
using pipeline::StageRecord;
namespace {

constexpr std::size_t kTrailFrames = 20;

// What one source (the ground truth, or a run) holds; each part is optional.
struct Source {
    std::string name;  // "truth" or "run"
    std::filesystem::path dir;
    std::optional<std::vector<core::Track>> tracks;
    std::optional<core::MaskTrackTable> mask_tracks;  ///< masks/tracks.json: local -> global ids
};

Source load_source(const std::string& name,
                   const std::filesystem::path& dir,
                   const core::SequenceInfo& info) {
    Source source{name, dir, std::nullopt, std::nullopt};
    if (std::filesystem::exists(dir / "boxes.json"))
        source.tracks = io::read_boxes(dir / "boxes.json", info.frame_count);
    if (std::filesystem::exists(dir / "masks" / "tracks.json"))
        source.mask_tracks = io::read_mask_tracks(dir / "masks" / "tracks.json", info);
    return source;
}

std::optional<std::vector<core::PointLabel>> labels_of(const Source& source,
                                                       std::size_t frame,
                                                       std::size_t num_points) {
    const auto path = source.dir / "points" / (io::frame_stem(frame) + ".bin");
    if (!std::filesystem::exists(path)) return std::nullopt;
    return io::read_point_labels(path, num_points);
}

// A camera's instance mask with every pixel holding its track's global id where tracks.json
// gives one, so that one object has one colour in every camera and on its box.
std::optional<render::IdMask> mask_of(const Source& source,
                                      const core::SequenceInfo& info,
                                      std::size_t camera,
                                      std::size_t frame) {
    const auto path =
        io::instance_mask_path(source.dir / "masks", info.cameras[camera].name, frame);
    if (!std::filesystem::exists(path)) return std::nullopt;
    io::Image16 image = io::read_png16(path);
    if (source.mask_tracks) {
        std::uint16_t last_id = 0;
        std::uint32_t last_global = 0;
        for (std::uint16_t& pixel : image.pixels) {
            if (pixel == 0) continue;
            if (pixel != last_id) {
                const core::MaskTrack* track = source.mask_tracks->find(camera, pixel);
                last_id = pixel;
                last_global = track && track->global_id > 0 ? track->global_id : pixel;
            }
            pixel = static_cast<std::uint16_t>(last_global);
        }
    }
    return render::IdMask{image.width_px, image.height_px, image.pixels};
}

std::vector<render::ColoredPoint> colored_points(
    const core::Frame& frame, const std::optional<std::vector<core::PointLabel>>& labels) {
    std::vector<render::ColoredPoint> points;
    std::size_t i = 0;
    for (const core::PointCloud& cloud : frame.lidar) {
        for (std::size_t k = 0; k < cloud.size(); ++k, ++i) {
            const Eigen::Vector3f p = cloud.xyz(k);
            render::Rgb color =
                labels ? render::class_color(static_cast<core::ClassId>((*labels)[i].class_id))
                       : render::depth_color(p.norm(), 60.0);
            points.push_back({p, color});
        }
    }
    return points;
}

std::vector<render::LabeledBox> boxes_at(const Source& source, std::size_t frame) {
    std::vector<render::LabeledBox> boxes;
    if (!source.tracks) return boxes;
    for (const core::Track& track : *source.tracks) {
        for (const core::TrackBox& box : track.boxes) {
            if (box.frame != frame) continue;
            boxes.push_back(
                {box.box, render::instance_color(track.id),
                 std::string(core::class_name(track.class_id)) + " " + std::to_string(track.id)});
        }
    }
    return boxes;
}

// Past centres of every track present in this frame, in this frame's vehicle frame.
std::vector<render::Trail> trails_at(const Source& source,
                                     const std::vector<core::FramePose>& poses,
                                     std::size_t frame) {
    std::vector<render::Trail> trails;
    if (!source.tracks) return trails;
    const core::SE3 T_vehicle_world = poses[frame].T_world_vehicle.inverse();
    for (const core::Track& track : *source.tracks) {
        render::Trail trail{{}, render::instance_color(track.id)};
        bool present = false;
        for (const core::TrackBox& box : track.boxes) {
            if (box.frame > frame || box.frame + kTrailFrames < frame) continue;
            present = present || box.frame == frame;
            const Eigen::Vector3d c =
                T_vehicle_world * (poses[box.frame].T_world_vehicle * box.box.center);
            trail.xy_vehicle.push_back(c.head<2>());
        }
        if (present && trail.xy_vehicle.size() > 1) trails.push_back(std::move(trail));
    }
    return trails;
}

// Quotes too: escaped text is safe inside an attribute as well.
std::string html_escape(const std::string& text) {
    return render::xml_escape(text);
}

std::string timings_table(const std::filesystem::path& run_dir) {
    const auto record = read_run_record(run_dir);
    if (!record || record->stages.empty()) return "";
    std::string html =
        "<h2>Stages</h2><table><tr><th>stage</th><th>seconds</th><th>counts</th></tr>";
    std::vector<std::string> order;
    for (const std::unique_ptr<Stage>& stage : make_stages())
        order.emplace_back(stage->name());
    for (const auto& [name, stage] : record->stages) {
        if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
    }
    for (const std::string& name : order) {
        const auto found = record->stages.find(name);
        if (found == record->stages.end()) continue;
        const StageRecord& stage = found->second;
        std::string counts;
        for (const auto& [key, value] : stage.counts)
            counts += key + " " + io::number_text(value) + "; ";
        html += "<tr><td>" + html_escape(name) + "</td><td>" + io::number_text(stage.seconds) +
                "</td><td>" + html_escape(counts) + "</td></tr>";
    }
    return html + "</table>" + timing_charts_html(*record, order);
}

// The truth (SEQ/gt, if any) and the run (if given), checked to belong to the sequence.
std::vector<Source> load_sources(const RenderOptions& options, const core::SequenceInfo& info) {
    if (options.run) {
        if (!std::filesystem::is_directory(*options.run)) {
            throw io::InputError(*options.run, "not a folder (expected a run folder)");
        }
        check_run_matches_sequence(*options.run, options.sequence);
    }
    std::vector<Source> sources;
    if (std::filesystem::is_directory(options.sequence / "gt")) {
        sources.push_back(load_source("truth", options.sequence / "gt", info));
    }
    if (options.run) sources.push_back(load_source("run", *options.run, info));
    return sources;
}

// Cameras: one panel per source, stacked (the raw image alone if there is none).
void render_cameras(const core::Frame& frame,
                    const core::SequenceInfo& info,
                    const std::vector<Source>& sources,
                    std::size_t f,
                    const std::filesystem::path& dir,
                    std::vector<render::CameraOverlay>& overlays) {
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        std::vector<core::Image8> panels;
        for (std::size_t s = 0; s < sources.size(); ++s) {
            const std::optional<render::IdMask> mask = mask_of(sources[s], info, c, f);
            overlays[s].mask = mask ? &*mask : nullptr;
            panels.push_back(
                render::draw_camera_view(frame.images[c], info.cameras[c], overlays[s]));
            overlays[s].mask = nullptr;
        }
        if (panels.empty()) panels.push_back(frame.images[c]);
        io::write_image8(dir / (info.cameras[c].name + ".png"), render::stacked(panels));
    }
}

// Bird's-eye views side by side (the cameras are done with the overlays, which move here).
void render_bev(const core::Frame& frame,
                const io::SequenceReader& sequence,
                const std::vector<Source>& sources,
                std::size_t f,
                const std::filesystem::path& dir,
                std::vector<render::CameraOverlay>& overlays) {
    std::vector<core::Image8> bev;
    for (std::size_t s = 0; s < sources.size(); ++s) {
        render::BevOverlay overlay{std::move(overlays[s].points), std::move(overlays[s].boxes),
                                   trails_at(sources[s], sequence.poses(), f),
                                   sources[s].name + "  frame " + std::to_string(f)};
        bev.push_back(render::draw_bev(overlay));
    }
    if (bev.empty())
        bev.push_back(render::draw_bev({colored_points(frame, std::nullopt), {}, {}, "lidar"}));
    io::write_image8(dir / "bev.png", render::side_by_side(bev));
}

// Occupancy slices where a source has them.
void render_occupancy(const std::vector<Source>& sources,
                      std::size_t f,
                      const std::filesystem::path& dir) {
    std::vector<core::Image8> occupancy;
    for (const Source& source : sources) {
        const auto path = source.dir / "occupancy" / (io::frame_stem(f) + ".npz");
        if (std::filesystem::exists(path)) {
            occupancy.push_back(render::draw_occupancy_top_down(io::read_occupancy(path)));
        }
    }
    if (!occupancy.empty())
        io::write_image8(dir / "occupancy.png", render::side_by_side(occupancy));
}

// Every picture of frame f: the cameras, the bird's-eye view, the occupancy.
void render_frame(const RenderOptions& options,
                  const io::SequenceReader& sequence,
                  const std::vector<Source>& sources,
                  std::size_t f) {
    const core::SequenceInfo& info = sequence.info();
    const core::Frame frame = sequence.read_frame(f);
    const std::filesystem::path dir = options.out / io::frame_stem(f);
    std::vector<std::optional<std::vector<core::PointLabel>>> labels;
    for (const Source& source : sources)
        labels.push_back(labels_of(source, f, frame.num_points()));
    // Each source's points and boxes, built once for all its cameras and its BEV.
    std::vector<render::CameraOverlay> overlays(sources.size());
    for (std::size_t s = 0; s < sources.size(); ++s) {
        overlays[s].points = colored_points(frame, labels[s]);
        overlays[s].boxes = boxes_at(sources[s], f);
    }
    render_cameras(frame, info, sources, f, dir, overlays);
    render_bev(frame, sequence, sources, f, dir, overlays);
    render_occupancy(sources, f, dir);
}

// The report: metrics (RUN/metrics.json, as zopp demo writes it), stage timings, pictures.
std::string index_html(const RenderOptions& options,
                       const core::SequenceInfo& info,
                       const std::vector<Source>& sources,
                       const std::vector<std::size_t>& frames) {
    std::string html =
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>zopp: " +
        html_escape(info.name) +
        "</title><style>body{font-family:sans-serif;background:#111;color:#ddd;margin:2em}"
        "img{max-width:100%;margin:4px 0}table{border-collapse:collapse}td,th{border:1px solid "
        "#444;"
        "padding:2px 8px}pre{background:#1b1b1b;padding:1em}"
        ".charts{display:flex;flex-wrap:wrap;gap:8px;margin:8px 0}</style></head><body>";
    html += "<h1>" + html_escape(info.name) + "</h1><p>" + std::to_string(info.frame_count) +
            " frames, " + std::to_string(info.cameras.size()) + " cameras, " +
            std::to_string(info.lidars.size()) + " LiDAR(s). Camera panels: " +
            (sources.empty() ? "images only" : sources.front().name) +
            (sources.size() > 1 ? " above, run below" : "") + ".</p>";
    if (options.run && std::filesystem::exists(*options.run / "metrics.json")) {
        const io::Json metrics = io::load_json_file(*options.run / "metrics.json", kMetricsFormat);
        // The charts, then the tables they draw (docs/report.md).
        html += "<h2>Metrics</h2>" + metrics_charts_html(metrics) + "<pre>" +
                html_escape(format_metrics_tables(metrics)) + "</pre>";
    }
    if (options.run) html += timings_table(*options.run);
    for (const std::size_t f : frames) {
        const std::string stem = io::frame_stem(f);
        html += "<h2>Frame " + std::to_string(f) + "</h2><img src=\"" + stem + "/bev.png\">";
        if (std::filesystem::exists(options.out / stem / "occupancy.png")) {
            html += "<img src=\"" + stem + "/occupancy.png\">";
        }
        for (const core::CameraSensor& camera : info.cameras) {
            html += "<div>" + html_escape(camera.name) + "</div><img src=\"" + stem + "/" +
                    camera.name + ".png\">";
        }
    }
    html += "</body></html>\n";
    return html;
}

}  // namespace

std::vector<std::size_t> parse_frame_list(const std::string& text, std::size_t frame_count) {
    std::set<std::size_t> frames;
    std::stringstream stream(text);
    std::string part;
    auto number = [&](const std::string& s) {
        std::size_t value = 0;
        const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (s.empty() || error != std::errc() || end != s.data() + s.size()) {
            throw std::invalid_argument("--frames: '" + s +
                                        "' is not a frame index (use a list like 0,5,10-20)");
        }
        if (value >= frame_count) {
            throw std::invalid_argument("--frames: frame " + s + " is beyond the sequence's " +
                                        std::to_string(frame_count) + " frames");
        }
        return value;
    };
    while (std::getline(stream, part, ',')) {
        const std::size_t dash = part.find('-');
        if (dash == std::string::npos) {
            frames.insert(number(part));
        } else {
            const std::size_t first = number(part.substr(0, dash));
            const std::size_t last = number(part.substr(dash + 1));
            if (last < first)
                throw std::invalid_argument("--frames: range '" + part + "' runs backwards");
            for (std::size_t f = first; f <= last; ++f)
                frames.insert(f);
        }
    }
    if (frames.empty()) throw std::invalid_argument("--frames: no frame given");
    return {frames.begin(), frames.end()};
}

RenderReport render_run(const RenderOptions& options) {
    const io::SequenceReader sequence(options.sequence);
    const core::SequenceInfo& info = sequence.info();
    const std::vector<Source> sources = load_sources(options, info);
    std::vector<std::size_t> frames = options.frames;
    if (frames.empty()) {
        for (std::size_t f = 0; f < info.frame_count; ++f)
            frames.push_back(f);
    }

    ProgressBar progress("render", frames.size(), options.show_progress);
    for_frames(frames.size(), &progress, [&](std::size_t k) {  // the first bad frame in the list
        render_frame(options, sequence, sources, frames[k]);
    });
    progress.finish();
    io::write_text_atomic(options.out / "index.html", index_html(options, info, sources, frames));
    return {frames.size() * (info.cameras.size() + 1), options.out / "index.html"};
}

}  // namespace zopp::commands
