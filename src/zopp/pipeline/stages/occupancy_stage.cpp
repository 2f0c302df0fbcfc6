// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/occupancy_stage.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <tbb/task_group.h>

#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/occupancy/stream.hpp"
#include "zopp/pipeline/config_table.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::pipeline {
namespace {

namespace fs = std::filesystem;
using occupancy::OccupancyConfig;

// The section's keys (pipeline/config_table.hpp): JSON both ways and the table of
// docs/occupancy.md come from here.
template <typename Visit>
void for_each_key(OccupancyConfig& c, Visit&& visit) {
    visit("voxel_m", c.voxel_m, "output voxel edge (Occ3D-Waymo)");
    visit("min_x_m", c.min_x_m, "grid extent along x, vehicle frame");
    visit("min_y_m", c.min_y_m, "along y");
    visit("min_z_m", c.min_z_m, "along z");
    visit("max_x_m", c.max_x_m, "grid extent along x, vehicle frame");
    visit("max_y_m", c.max_y_m, "along y");
    visit("max_z_m", c.max_z_m, "along z");
    visit("world_voxel_m", c.world_voxel_m, "cell edge of the fused scene (world and box frames)");
    visit("min_hits", c.min_hits, "fused hits a background voxel needs");
    visit("min_class_votes", c.min_class_votes,
          "votes a background voxel's class needs; fewer: 255");
    visit("box_margin_m", c.box_margin_m, "points this close to a moving box are the object's");
    visit("ground_clearance_m", c.ground_clearance_m,
          "stuff points this close above a moving box's bottom stay background");
    visit("carve_min_passes", c.carve_min_passes,
          "rays that must pass a background surface (ending beyond, none in it) to carve it; "
          "0 = off");
    visit("camera_ray_stride_px", c.camera_ray_stride_px,
          "camera visibility: every n-th pixel in each direction");
    visit("max_camera_rays", c.max_camera_rays,
          "at most this many camera rays per camera (larger stride for big images)");
    visit("max_memory_mb", c.max_memory_mb,
          "a grid whose per-frame working memory exceeds this is refused");
    visit("box_fill_shrink_m", c.box_fill_shrink_m,
          "vehicle boxes' hidden inside is filled, shrunk by this; negative = off");
    visit("extend_buildings", c.extend_buildings, "facades continue up through unobserved space");
    visit("ground_fill_steps", c.ground_fill_steps,
          "ground gap filling, in voxels from observed ground; 0 = off");
}

const fs::path kConfigSource = "config";

// The lift stage's labels of frame f (points: the frame's point count).
std::vector<core::PointLabel> read_labels(const fs::path& points_dir,
                                          std::size_t f,
                                          std::size_t points) {
    const fs::path labels_path = points_dir / (io::frame_stem(f) + ".bin");
    if (!fs::exists(labels_path))
        throw io::InputError(labels_path,
                             "missing: the lift stage wrote no labels for "
                             "this frame (run it again: --from lift)");
    return io::read_point_labels(labels_path, points);
}

// Writes the grids in the background, one at a time, while the next frames fuse and decode:
// the npz deflate, its CRC and the file write (about 12 ms a frame) are serial, the decode is
// parallel. At most one grid waits (7 MB at Occ3D-Waymo's size). Frames come in order and are
// counted in order, so the files and the counts do not depend on the thread count.
class GridWriter {
  public:
    explicit GridWriter(fs::path dir) : dir_(std::move(dir)) {}
    GridWriter(const GridWriter&) = delete;
    GridWriter& operator=(const GridWriter&) = delete;
    ~GridWriter() = default;  // task_group's destructor waits (a throw unwinds through it)

    void write(std::size_t f, core::OccupancyGrid&& grid) {
        tasks_.wait();  // the previous grid's write; rethrows its error
        grid_ = std::move(grid);
        frame_ = f;
        tasks_.run([this] {
            count(grid_);
            io::write_occupancy(dir_ / (io::frame_stem(frame_) + ".npz"), grid_);
        });
    }
    /// Waits for the last write (rethrows its error).
    void finish() { tasks_.wait(); }
    [[nodiscard]] double occupied() const { return occupied_; }
    [[nodiscard]] double moving() const { return moving_; }

  private:
    void count(const core::OccupancyGrid& grid) {
        for (std::size_t v = 0; v < grid.num_voxels(); ++v) {
            if (grid.semantics[v] == core::kOccFree) continue;
            occupied_ += 1.0;
            if (grid.flow[2 * v] != 0.0F || grid.flow[2 * v + 1] != 0.0F) moving_ += 1.0;
        }
    }

    fs::path dir_;
    tbb::task_group tasks_;
    core::OccupancyGrid grid_;
    std::size_t frame_ = 0;
    double occupied_ = 0.0;
    double moving_ = 0.0;
};

class OccupancyStage final : public Stage {
  public:
    [[nodiscard]] std::string_view name() const override { return "occupancy"; }
    [[nodiscard]] std::vector<std::string> config_sections() const override {
        return {"occupancy"};
    }
    [[nodiscard]] nlohmann::json default_config() const override {
        return {{"occupancy", occupancy_config_to_json(OccupancyConfig{})}};
    }
    [[nodiscard]] std::vector<fs::path> outputs(const core::SequenceInfo& info) const override {
        std::vector<fs::path> files;
        files.reserve(info.frame_count);
        for (std::size_t f = 0; f < info.frame_count; ++f)
            files.push_back(fs::path("occupancy") / (io::frame_stem(f) + ".npz"));
        return files;
    }
    void run(StageContext& context) const override;
};

void OccupancyStage::run(StageContext& context) const {
    const OccupancyConfig config = occupancy_config_from_json(
        context.config.contains("occupancy") ? context.config.at("occupancy")
                                             : occupancy_config_to_json(OccupancyConfig{}));
    const io::SequenceReader& sequence = context.sequence;
    const core::SequenceInfo& info = sequence.info();
    const fs::path boxes_path = context.run_dir / "boxes.json";
    const fs::path points_dir = context.run_dir / "points";
    if (!fs::exists(boxes_path))
        throw io::InputError(boxes_path,
                             "missing: occupancy needs the boxes stage's tracks (run the boxes "
                             "stage first, e.g. zopp run ... --from boxes)");
    if (!fs::is_directory(points_dir))
        throw io::InputError(points_dir,
                             "missing: occupancy needs the lift stage's per-point labels (run the "
                             "lift stage first, e.g. zopp run ... --from lift)");
    const std::vector<core::Track> tracks = io::read_boxes(boxes_path, info.frame_count);

    const fs::path out_dir = context.run_dir / "occupancy";
    fs::create_directories(out_dir);
    GridWriter writer(out_dir);
    const std::size_t n = info.frame_count;
    occupancy::StreamCallbacks io;
    io.read = [&](std::size_t f, bool with_labels) {
        occupancy::FrameInput in;
        in.clouds.reserve(info.lidars.size());
        std::size_t points = 0;
        for (std::size_t l = 0; l < info.lidars.size(); ++l) {
            in.clouds.push_back(sequence.read_lidar(f, l));
            points += in.clouds.back().size();
        }
        if (with_labels) in.labels = read_labels(points_dir, f, points);
        return in;
    };
    io.write = [&](std::size_t f, core::OccupancyGrid&& grid) { writer.write(f, std::move(grid)); };
    // Two passes (occupancy/stream.hpp): the moving objects, then the world fused and decoded.
    std::optional<ProgressBar> objects(std::in_place, "occupancy: objects", n,
                                       context.show_progress);
    std::optional<ProgressBar> decode;
    io.progress = [&](int pass, std::size_t) {
        if (pass == 1) return objects->advance();
        if (!decode) {
            objects.reset();  // ends its line
            decode.emplace("occupancy: world + decode", n, context.show_progress);
        }
        decode->advance();
    };
    const occupancy::StreamStats streamed =
        occupancy::reconstruct_streamed(config, info, sequence.poses(), tracks, io);
    writer.finish();
    const occupancy::ReconstructionStats& stats = streamed.reconstruction;
    context.counts["frames"] = static_cast<double>(n);
    context.counts["static_points"] = static_cast<double>(stats.static_points);
    context.counts["object_points"] = static_cast<double>(stats.object_points);
    context.counts["dropped_points"] = static_cast<double>(stats.dropped_points);
    context.counts["static_surfels"] = static_cast<double>(stats.static_surfels);
    context.counts["object_surfels"] = static_cast<double>(stats.object_surfels);
    context.counts["moving_tracks"] = static_cast<double>(stats.dynamic_tracks);
    const auto per_frame = [n](double total) {
        return n > 0 ? total / static_cast<double>(n) : 0.0;
    };
    context.counts["occupied_voxels_per_frame"] = per_frame(writer.occupied());
    context.counts["moving_voxels_per_frame"] = per_frame(writer.moving());
}

}  // namespace

nlohmann::json occupancy_config_to_json(const OccupancyConfig& config) {
    return config_to_json(config, [](OccupancyConfig& c, auto&& visit) { for_each_key(c, visit); });
}

OccupancyConfig occupancy_config_from_json(const nlohmann::json& section) {
    const OccupancyConfig config = config_from_json<OccupancyConfig>(
        section, "occupancy", [](OccupancyConfig& c, auto&& visit) { for_each_key(c, visit); });
    try {
        occupancy::validate(config);
    } catch (const std::invalid_argument& e) {
        throw io::InputError(kConfigSource, std::string("occupancy.") + e.what());
    }
    return config;
}

std::string occupancy_config_table() {
    return config_markdown_table<OccupancyConfig>(
        [](OccupancyConfig& c, auto&& visit) { for_each_key(c, visit); });
}

std::unique_ptr<Stage> make_occupancy_stage() {
    return std::make_unique<OccupancyStage>();
}

}  // namespace zopp::pipeline
