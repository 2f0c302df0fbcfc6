// SPDX-License-Identifier: MIT
#include "zopp/commands/view_run.hpp"

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/run_record.hpp"
#include "zopp/view/view_frame.hpp"
#include "zopp/view/view_html.hpp"

namespace zopp::commands {

using pipeline::check_run_matches_sequence;
using pipeline::for_frames;
using pipeline::ProgressBar;
namespace {

// The run's (or the truth's) outputs that the view draws; each part optional.
struct Source {
    std::filesystem::path dir;
    bool truth = false;
    std::vector<core::Track> tracks;
    std::optional<core::MaskTrackTable> mask_tracks;
};

Source load_source(const std::filesystem::path& dir, bool truth, const core::SequenceInfo& info) {
    Source source{dir, truth, {}, std::nullopt};
    if (std::filesystem::exists(dir / "boxes.json"))
        source.tracks = io::read_boxes(dir / "boxes.json", info.frame_count);
    if (!truth && std::filesystem::exists(dir / "masks" / "tracks.json"))
        source.mask_tracks = io::read_mask_tracks(dir / "masks" / "tracks.json", info);
    return source;
}

// Per sequence frame, the (track index, box) pairs of every source, run first.
using FrameBoxes = std::vector<std::vector<std::pair<std::size_t, const core::TrackBox*>>>;

FrameBoxes index_boxes(const std::vector<Source>& sources,
                       std::size_t frame_count,
                       std::vector<view::ViewTrack>& tracks) {
    FrameBoxes by_frame(frame_count);
    for (const Source& source : sources) {
        for (const core::Track& track : source.tracks) {
            const std::size_t index = tracks.size();
            tracks.push_back({track.id, track.class_id, track.motion, source.truth});
            for (const core::TrackBox& box : track.boxes)
                by_frame[box.frame].emplace_back(index, &box);
        }
    }
    return by_frame;
}

// The camera's image with the run's instance masks blended in (ids made global through
// tracks.json, so an object has one colour in every camera), scaled and JPEG-encoded.
std::vector<std::uint8_t> camera_jpeg(const core::Image8& image,
                                      const Source* run,
                                      const core::SequenceInfo& info,
                                      std::size_t camera,
                                      std::size_t frame,
                                      const view::ViewConfig& config) {
    core::Image8 shown = image;
    if (run) {
        const auto path =
            io::instance_mask_path(run->dir / "masks", info.cameras[camera].name, frame);
        if (std::filesystem::exists(path)) {
            io::Image16 mask = io::read_png16(path);
            if (run->mask_tracks) {
                for (std::uint16_t& id : mask.pixels) {
                    if (id == 0) continue;
                    const core::MaskTrack* track = run->mask_tracks->find(camera, id);
                    if (track && track->global_id > 0)
                        id = static_cast<std::uint16_t>(track->global_id);
                }
            }
            shown = view::blend_mask(shown, mask, config.mask_alpha);
        }
    }
    return io::encode_jpeg8(view::fit_width(shown, config.image_width_px), config.jpeg_quality);
}

double image_scale(const core::CameraSensor& camera, const view::ViewConfig& config) {
    const int width = camera.model.width_px();
    if (config.image_width_px <= 0 || width <= config.image_width_px) return 1.0;
    return static_cast<double>(config.image_width_px) / width;
}

view::ViewFrame make_frame(const io::SequenceReader& sequence,
                           std::size_t f,
                           const std::vector<Source>& sources,
                           const FrameBoxes& boxes,
                           const view::ViewScene& scene) {
    const core::SequenceInfo& info = sequence.info();
    const core::Frame frame = sequence.read_frame(f);
    std::vector<core::PointXYZI> points;
    for (const core::PointCloud& cloud : frame.lidar)
        points.insert(points.end(), cloud.points.begin(), cloud.points.end());
    std::vector<core::PointLabel> labels;
    for (const Source& source : sources) {
        const auto path = source.dir / "points" / (io::frame_stem(f) + ".bin");
        if (scene.label_source == (source.truth ? "truth" : "run") && std::filesystem::exists(path))
            labels = io::read_point_labels(path, points.size());
    }
    view::ViewFrame out;
    out.index = f;
    out.timestamp_s = frame.pose.timestamp_s;
    out.T_world_vehicle = frame.pose.T_world_vehicle;
    out.points =
        view::pack_points(points, labels, scene.config.max_points_per_frame, scene.intensity_scale);
    for (const auto& [track, box] : boxes[f]) {
        view::ViewBox view_box{track, *box, {}};
        for (const core::CameraSensor& camera : info.cameras)
            view_box.camera_segments.push_back(
                view::box_segments(camera, box->box, image_scale(camera, scene.config)));
        out.boxes.push_back(std::move(view_box));
    }
    const Source* run = nullptr;
    for (const Source& source : sources)
        if (!source.truth) run = &source;
    if (scene.config.image_width_px > 0) {
        for (std::size_t c = 0; c < info.cameras.size(); ++c)
            out.camera_jpeg.push_back(camera_jpeg(frame.images[c], run, info, c, f, scene.config));
    }
    return out;
}

// Which source's per-point labels colour the points: the run's where it has them.
std::string label_source(const std::vector<Source>& sources, std::size_t first_frame) {
    for (const bool truth : {false, true}) {
        for (const Source& source : sources) {
            if (source.truth == truth &&
                std::filesystem::exists(source.dir / "points" /
                                        (io::frame_stem(first_frame) + ".bin")))
                return truth ? "truth" : "run";
        }
    }
    return "";
}

std::string read_library(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        throw io::InputError(path,
                             "three.js not found: install Debian's libjs-three or pass "
                             "--three-dir DIR (the folder holding three.min.js)");
    }
    return io::read_file_text(path);
}

}  // namespace

ViewReport view_run(const ViewOptions& options) {
    const io::SequenceReader sequence(options.sequence);
    const core::SequenceInfo& info = sequence.info();
    // The libraries first: a missing one must fail before the long part.
    const std::string three = read_library(options.three_dir / "three.min.js");
    const std::string orbit =
        read_library(options.three_dir / "examples" / "js" / "controls" / "OrbitControls.js");
    std::vector<Source> sources;
    if (options.run) {
        if (!std::filesystem::is_directory(*options.run))
            throw io::InputError(*options.run, "not a folder (expected a run folder)");
        check_run_matches_sequence(*options.run, options.sequence);
        sources.push_back(load_source(*options.run, false, info));
    }
    if (std::filesystem::is_directory(options.sequence / "gt"))
        sources.push_back(load_source(options.sequence / "gt", true, info));
    std::vector<std::size_t> frames = options.frames;
    if (frames.empty()) {
        for (std::size_t f = 0; f < info.frame_count; ++f)
            frames.push_back(f);
    }

    view::ViewScene scene;
    scene.sequence_name = info.name;
    if (options.run) scene.run_name = options.run->lexically_normal().filename().string();
    if (scene.run_name.empty() && options.run)
        scene.run_name = options.run->lexically_normal().parent_path().filename().string();
    scene.frame_rate_hz = info.frame_rate_hz;
    scene.config = options.config;
    scene.label_source = frames.empty() ? "" : label_source(sources, frames.front());
    if (!frames.empty() && !info.lidars.empty())
        scene.intensity_scale =
            view::intensity_scale_of(sequence.read_lidar(frames.front(), 0).points);
    for (const core::CameraSensor& camera : info.cameras) {
        const double scale = image_scale(camera, options.config);
        scene.cameras.push_back({camera.name,
                                 static_cast<int>(std::lround(camera.model.width_px() * scale)),
                                 static_cast<int>(std::lround(camera.model.height_px() * scale))});
    }
    const FrameBoxes boxes = index_boxes(sources, info.frame_count, scene.tracks);
    scene.frames.resize(frames.size());
    ProgressBar progress("view", frames.size(), options.show_progress);
    for_frames(frames.size(), &progress, [&](std::size_t k) {
        scene.frames[k] = make_frame(sequence, frames[k], sources, boxes, scene);
    });
    progress.finish();

    const std::string html = view::view_html(scene, {three, orbit});
    io::write_text_atomic(options.out, html);
    ViewReport report{frames.size(), 0, 0, html.size()};
    for (const view::ViewFrame& frame : scene.frames)
        for (const view::ViewBox& box : frame.boxes)
            (scene.tracks[box.track].truth ? report.truth_boxes : report.run_boxes) += 1;
    return report;
}

}  // namespace zopp::commands
