// SPDX-License-Identifier: MIT
#include "zopp/commands/synth_writer.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <system_error>
#include <unistd.h>

#include <tbb/parallel_for.h>

#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/synth_scenario.hpp"
#include "zopp/synth/frame.hpp"
#include "zopp/synth/world.hpp"

namespace zopp::commands {

using pipeline::ProgressBar;
using pipeline::scenario_to_json;
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// What is kept of a frame after its files are written: boxes and counts for the sequence files.
struct FrameRecord {
    std::vector<synth::FrameBox> boxes;
    synth::FrameStats stats;
    std::vector<std::set<std::uint16_t>> visible;  ///< per camera: the track ids in its masks
};

void check_output_folder(const fs::path& out) {
    std::error_code error;
    const fs::file_status status = fs::status(out, error);
    if (fs::exists(status)) {
        if (!fs::is_directory(status)) throw io::InputError(out, "exists and is not a folder");
        if (!fs::is_empty(out, error) || error) {
            throw io::InputError(out,
                                 "already exists and is not empty (choose a new folder, or "
                                 "remove this one first)");
        }
    }
}

fs::path make_temporary_sibling(const fs::path& out) {
    const fs::path absolute = fs::absolute(out).lexically_normal();
    const fs::path parent =
        absolute.has_filename() ? absolute.parent_path() : absolute.parent_path().parent_path();
    const std::string name =
        (absolute.has_filename() ? absolute.filename() : absolute.parent_path().filename())
            .string();
    std::error_code error;
    fs::create_directories(parent, error);
    if (error) {
        throw io::InputError(parent,
                             "cannot create the output's parent folder: " + error.message());
    }
    const fs::path temporary = parent / (name + ".tmp-" + std::to_string(::getpid()));
    fs::remove_all(temporary, error);  // a leftover of an earlier process with our pid
    if (!fs::create_directory(temporary, error) || error) {
        throw io::InputError(parent, "cannot write the output folder here: " +
                                         (error ? error.message() : std::string("unknown error")));
    }
    return temporary;
}

void write_frame_files(const fs::path& root,
                       const core::SequenceInfo& info,
                       const synth::SynthFrame& frame) {
    io::write_frame(root, info, frame.frame);
    const std::string stem = io::frame_stem(frame.frame.pose.index);
    const fs::path gt = root / "gt";
    io::write_point_labels(gt / "points" / (stem + ".bin"), frame.labels);
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        const core::CameraSensor& camera = info.cameras[c];
        const synth::CameraView& view = frame.views[c];
        io::write_png16(
            io::instance_mask_path(gt / "masks", camera.name, frame.frame.pose.index),
            io::Image16{camera.model.width_px(), camera.model.height_px(), view.instance});
        io::write_image8(
            io::semantic_mask_path(gt / "masks", camera.name, frame.frame.pose.index),
            core::Image8{camera.model.width_px(), camera.model.height_px(), 1, view.semantic});
    }
    io::write_occupancy(gt / "occupancy" / (stem + ".npz"), frame.occupancy);
}

std::vector<core::Track> assemble_tracks(const synth::World& world,
                                         const std::vector<FrameRecord>& records) {
    std::vector<core::Track> tracks(world.agents.size());
    for (std::size_t i = 0; i < world.agents.size(); ++i) {
        tracks[i].id = world.agents[i].id;
        tracks[i].class_id = world.agents[i].model.class_id;
        tracks[i].motion = world.agents[i].motion;
    }
    for (std::size_t f = 0; f < records.size(); ++f) {
        for (const synth::FrameBox& box : records[f].boxes) {
            core::TrackBox track_box;
            track_box.frame = f;
            track_box.box = box.box;
            track_box.score = 1.0;
            track_box.num_points = box.num_points;
            track_box.difficulty = box.difficulty;
            tracks[box.track_id - 1].boxes.push_back(track_box);
        }
    }
    std::erase_if(tracks, [](const core::Track& track) { return track.boxes.empty(); });
    return tracks;
}

core::MaskTrackTable mask_tracks(const synth::World& world,
                                 const std::vector<FrameRecord>& records) {
    core::MaskTrackTable table;
    table.cameras.resize(world.sensors.cameras.size());
    for (std::size_t c = 0; c < world.sensors.cameras.size(); ++c) {
        std::set<std::uint16_t> ids;
        for (const FrameRecord& record : records)
            ids.insert(record.visible[c].begin(), record.visible[c].end());
        for (const std::uint16_t id : ids) {
            core::MaskTrack track;
            track.id = id;
            track.class_id = world.agents[id - 1u].model.class_id;
            track.prompt = std::string(core::class_name(track.class_id));
            track.score = 1.0;
            track.global_id = id;
            table.cameras[c].push_back(std::move(track));
        }
    }
    return table;
}

Json stats_json(const synth::World& world,
                const std::vector<FrameRecord>& records,
                const std::vector<core::Track>& tracks,
                const SynthSummary& summary) {
    Json frames = Json::array();
    for (std::size_t f = 0; f < records.size(); ++f) {
        const synth::FrameStats& s = records[f].stats;
        Json per_camera = Json::object();
        for (std::size_t c = 0; c < world.sensors.cameras.size(); ++c)
            per_camera[world.sensors.cameras[c].name] = s.parallax.per_camera[c];
        frames.push_back({{"index", f},
                          {"lidar_rays", s.lidar_rays},
                          {"lidar_points", s.lidar_points},
                          {"boxes", s.boxes},
                          {"boxes_with_points", s.boxes_with_points},
                          {"parallax_occluded_points",
                           {{"total", s.parallax.points},
                            {"of_things", s.parallax.thing_points},
                            {"per_camera", std::move(per_camera)}}}});
    }
    std::map<std::string, std::size_t> by_class;
    for (const core::Track& track : tracks)
        ++by_class[std::string(core::class_name(track.class_id))];
    Json classes = Json::object();
    for (const auto& [name, n] : by_class)
        classes[name] = n;
    return {{"format", kSynthStatsFormat},
            {"scenario", scenario_to_json(world.scenario)},
            {"seed", world.seed},
            {"summary",
             {{"frames", summary.frames},
              {"tracks", tracks.size()},
              {"tracks_by_class", std::move(classes)},
              {"lidar_points_mean", summary.mean_points},
              {"lidar_points_min", summary.min_points},
              {"parallax_occluded_points_mean", summary.mean_parallax_points},
              {"parallax_occluded_points_min", summary.min_parallax_points},
              {"frames_with_parallax_occlusion", summary.frames_with_parallax}}},
            {"frames", std::move(frames)}};
}

}  // namespace

SynthSummary write_synth_sequence(const SynthRequest& request) {
    const auto start = std::chrono::steady_clock::now();
    check_output_folder(request.out);
    const fs::path temporary = make_temporary_sibling(request.out);
    try {
        const synth::World world = synth::generate_world(request.scenario, request.seed);
        if (world.agents.size() > 65535) {
            throw io::InputError("--frames",
                                 "too many objects for 16-bit mask ids; use fewer frames");
        }
        const core::SequenceInfo& info = world.sensors;
        io::write_sequence_info(temporary, info);
        io::write_poses(temporary, world.ego_poses);
        for (const core::CameraSensor& camera : info.cameras)
            fs::create_directories(temporary / "gt" / "masks" / camera.name);
        fs::create_directories(temporary / "gt" / "points");
        fs::create_directories(temporary / "gt" / "occupancy");

        const auto rays = synth::camera_ray_tables(world);
        std::vector<FrameRecord> records(world.frame_count);
        {
            ProgressBar progress("synth", world.frame_count, request.show_progress);
            tbb::parallel_for(std::size_t{0}, world.frame_count, [&](std::size_t f) {
                if (request.cancel != nullptr && request.cancel->load()) throw SynthCancelled();
                synth::SynthFrame frame = synth::generate_frame(world, f, rays);
                write_frame_files(temporary, info, frame);
                FrameRecord& record = records[f];
                record.boxes = std::move(frame.boxes);
                record.stats = frame.stats;
                for (const synth::CameraView& view : frame.views) {
                    std::set<std::uint16_t> ids(view.instance.begin(), view.instance.end());
                    ids.erase(0);
                    record.visible.push_back(std::move(ids));
                }
                progress.advance();
            });
        }
        if (request.cancel != nullptr && request.cancel->load()) throw SynthCancelled();

        SynthSummary summary;
        summary.frames = world.frame_count;
        summary.min_points = SIZE_MAX;
        summary.min_parallax_points = SIZE_MAX;
        for (const FrameRecord& record : records) {
            const synth::FrameStats& s = record.stats;
            summary.mean_points += static_cast<double>(s.lidar_points);
            summary.min_points = std::min(summary.min_points, s.lidar_points);
            summary.mean_parallax_points += static_cast<double>(s.parallax.points);
            summary.min_parallax_points = std::min(summary.min_parallax_points, s.parallax.points);
            if (s.parallax.points > 0) ++summary.frames_with_parallax;
        }
        summary.mean_points /= static_cast<double>(records.size());
        summary.mean_parallax_points /= static_cast<double>(records.size());

        const std::vector<core::Track> tracks = assemble_tracks(world, records);
        summary.tracks = tracks.size();
        io::write_boxes(temporary / "gt" / "boxes.json", tracks);
        io::write_mask_tracks(temporary / "gt" / "masks" / "tracks.json", world.sensors,
                              mask_tracks(world, records));
        io::write_json_atomic(temporary / "gt" / "stats.json",
                              stats_json(world, records, tracks, summary));

        // Into place: rename() replaces an empty folder at out atomically.
        std::error_code error;
        fs::rename(temporary, request.out, error);
        if (error) {
            throw io::InputError(
                request.out, "cannot move the finished sequence into place: " + error.message());
        }
        summary.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return summary;
    } catch (...) {
        std::error_code ignored;
        fs::remove_all(temporary, ignored);
        throw;
    }
}

}  // namespace zopp::commands
