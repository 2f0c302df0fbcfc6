// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/lift_stage.hpp"

#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "zopp/io/error.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::pipeline {
namespace {

class LiftStage final : public Stage {
  public:
    [[nodiscard]] std::string_view name() const override { return "lift"; }
    [[nodiscard]] std::vector<std::string> config_sections() const override { return {"lift"}; }
    [[nodiscard]] nlohmann::json default_config() const override {
        return {{"lift", lift_default_config()}};
    }
    [[nodiscard]] std::vector<std::filesystem::path> outputs(
        const core::SequenceInfo& info) const override {
        std::vector<std::filesystem::path> files;
        for (std::size_t f = 0; f < info.frame_count; ++f)
            files.push_back(std::filesystem::path("points") / (io::frame_stem(f) + ".bin"));
        return files;
    }
    void run(StageContext& context) const override;
};

// The frame's LiDARs, concatenated in the sequence's order (non-finite points kept: the lift
// skips and counts them).
void read_frame_points(const io::SequenceReader& sequence,
                       std::size_t f,
                       std::vector<core::PointXYZI>& points) {
    points.clear();
    for (const core::LidarSensor& lidar : sequence.info().lidars) {
        const core::PointCloud cloud = io::read_lidar_file(
            io::lidar_file(sequence.path(), f, lidar.name), /*allow_non_finite=*/true);
        points.insert(points.end(), cloud.points.begin(), cloud.points.end());
    }
}

// The cameras' PNGs decode in parallel; the first bad camera (in order) is reported.
void read_frame_masks(const std::filesystem::path& masks_dir,
                      const core::SequenceInfo& info,
                      const core::MaskTrackTable& table,
                      std::size_t f,
                      std::vector<io::CameraMasks>& masks,
                      std::vector<std::exception_ptr>& errors) {
    tbb::parallel_for(std::size_t{0}, info.cameras.size(), [&](std::size_t c) {
        try {
            errors[c] = nullptr;
            masks[c] = io::read_camera_masks(masks_dir, info, c, f, &table);
        } catch (...) {
            errors[c] = std::current_exception();
        }
    });
    for (const std::exception_ptr& error : errors)
        if (error) std::rethrow_exception(error);
}

// The lift's view of each camera: its calibration, this frame's masks and its tracks.
void bind_cameras(const core::SequenceInfo& info,
                  const core::MaskTrackTable& table,
                  const std::vector<io::CameraMasks>& masks,
                  std::vector<lift::LiftCamera>& cameras) {
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        cameras[c].sensor = &info.cameras[c];
        cameras[c].instance = masks[c].instance.pixels;
        cameras[c].semantic = masks[c].semantic.pixels;
        cameras[c].tracks = c < table.cameras.size()
                                ? std::span<const core::MaskTrack>(table.cameras[c])
                                : std::span<const core::MaskTrack>();
    }
}

void add_counts(const lift::LiftCounts& c, lift::LiftCounts& total) {
    total.points += c.points;
    total.non_finite += c.non_finite;
    total.in_view += c.in_view;
    total.labeled += c.labeled;
    total.thing_points += c.thing_points;
    total.parallax_removed += c.parallax_removed;
    total.dbscan_removed += c.dbscan_removed;
    total.ground_removed += c.ground_removed;
    total.size_removed += c.size_removed;
    total.behind_removed += c.behind_removed;
    total.instances += c.instances;
    total.parallax.windows_split += c.parallax.windows_split;
    total.parallax.rect_many_near += c.parallax.rect_many_near;
    total.parallax.rect_single_near += c.parallax.rect_single_near;
}

void record_counts(const lift::LiftCounts& total, StageContext& context) {
    auto count = [&](const char* key, std::size_t value) {
        context.counts[key] = static_cast<double>(value);
    };
    count("points", total.points);
    count("points_non_finite_skipped", total.non_finite);
    count("points_in_view", total.in_view);
    count("points_labeled", total.labeled);
    count("points_things", total.thing_points);
    count("points_parallax_removed", total.parallax_removed);
    count("points_dbscan_removed", total.dbscan_removed);
    count("points_ground_removed", total.ground_removed);
    count("points_size_removed", total.size_removed);
    count("points_behind_removed", total.behind_removed);
    count("instances_per_frame_sum", total.instances);
    count("parallax_windows_split", total.parallax.windows_split);
    count("parallax_rect_many_near", total.parallax.rect_many_near);
    count("parallax_rect_single_near", total.parallax.rect_single_near);
}

// One frame's buffers. Each thread has its own; tbb::this_task_arena::isolate keeps a thread
// from starting another frame on them while it waits inside a frame's parallel loops.
struct FrameBuffers {
    lift::LiftWorkspace workspace;
    lift::LiftResult result;
    std::vector<core::PointXYZI> points;
    std::vector<io::CameraMasks> masks;
    std::vector<std::exception_ptr> errors;
    std::vector<lift::LiftCamera> cameras;
};

void LiftStage::run(StageContext& context) const {
    const lift::LiftConfig config = lift_config_from_json(context.config.at("lift"));
    const io::SequenceReader& sequence = context.sequence;
    const core::SequenceInfo& info = sequence.info();
    const std::filesystem::path masks_dir = context.run_dir / "masks";
    const core::MaskTrackTable table = io::read_mask_tracks(masks_dir / "tracks.json", info);
    const std::filesystem::path points_dir = context.run_dir / "points";
    std::filesystem::create_directories(points_dir);

    // Frames in parallel: a frame's lift depends on that frame alone (the workspace only keeps
    // buffers), and its serial parts (reading, the ground model, writing) overlap other frames'.
    tbb::enumerable_thread_specific<FrameBuffers> buffers;
    std::vector<lift::LiftCounts> counts(info.frame_count);
    ProgressBar progress("lift", info.frame_count, context.show_progress);
    for_frames(info.frame_count, &progress, [&](std::size_t f) {
        tbb::this_task_arena::isolate([&] {
            FrameBuffers& b = buffers.local();
            b.masks.resize(info.cameras.size());
            b.errors.resize(info.cameras.size());
            b.cameras.resize(info.cameras.size());
            read_frame_points(sequence, f, b.points);
            read_frame_masks(masks_dir, info, table, f, b.masks, b.errors);
            bind_cameras(info, table, b.masks, b.cameras);
            lift::lift_points(b.points, b.cameras, config, b.result, b.workspace);
            io::write_point_labels(points_dir / (io::frame_stem(f) + ".bin"), b.result.labels);
            counts[f] = b.result.counts;
        });
    });
    progress.finish();
    lift::LiftCounts total;
    for (const lift::LiftCounts& c : counts)
        add_counts(c, total);
    record_counts(total, context);
}

}  // namespace

std::unique_ptr<Stage> make_lift_stage() {
    return std::make_unique<LiftStage>();
}

}  // namespace zopp::pipeline
