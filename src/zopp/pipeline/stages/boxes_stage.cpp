// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/boxes_stage.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <span>
#include <vector>

#include "zopp/boxes/reexpress.hpp"
#include "zopp/boxes/track_assembly.hpp"
#include "zopp/ground/pose_level.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::pipeline {

namespace {

using Json = nlohmann::json;

// The folder of the per-point labels (boxes.labels, boxes_stage.hpp): the lift stage's
// RUN/points, or the sequence's truth labels SEQ/gt/points (lidarseg, or the points inside the
// truth boxes: formats.md).
std::filesystem::path labels_dir(const StageContext& context, LabelSource labels) {
    if (labels == LabelSource::kTruth) {
        const std::filesystem::path dir = context.sequence.path() / "gt" / "points";
        if (!std::filesystem::is_directory(dir))
            throw io::InputError(dir,
                                 "missing: boxes.labels=truth reads the sequence's truth point "
                                 "labels (this sequence has none)");
        return dir;
    }
    const std::filesystem::path dir = context.run_dir / "points";
    if (!std::filesystem::is_directory(dir))
        throw io::InputError(dir,
                             "missing: the boxes stage reads the lift stage's "
                             "per-point labels (run the lift stage first)");
    return dir;
}

// Levels the frames' poses in place; returns the log's own (empty where nothing was levelled).
// Poses whose frames' ground already agrees within 5 cm RMS are left exactly alone (a synthetic
// drive, a good INS). run.json says what was done: poses_levelled (0/1), the ground's RMS
// disagreement before and after, and the largest height correction.
std::vector<core::SE3> level_frame_poses(std::span<const ground::GroundModel> grounds,
                                         std::vector<boxes::FrameContext>& frames,
                                         std::map<std::string, double>& counts) {
    std::vector<core::SE3> original;
    for (const boxes::FrameContext& f : frames)
        original.push_back(f.T_world_vehicle);
    const ground::PoseLevelResult levelled =
        ground::level_poses(grounds, original, ground::PoseLevelConfig{});
    double max_dz_m = 0.0;
    for (std::size_t i = 0; i < frames.size() && levelled.applied; ++i) {
        frames[i].T_world_vehicle = levelled.T_world_vehicle[i];
        max_dz_m = std::max(max_dz_m, std::abs(levelled.dz_m[i]));
    }
    counts["poses_levelled"] = levelled.applied ? 1.0 : 0.0;
    counts["pose_ground_rms_before_mm"] = std::round(1000.0 * levelled.rms_before_m);
    counts["pose_ground_rms_after_mm"] =
        std::round(1000.0 * (levelled.applied ? levelled.rms_after_m : levelled.rms_before_m));
    counts["pose_max_dz_mm"] = std::round(1000.0 * max_dz_m);
    return levelled.applied ? original : std::vector<core::SE3>{};
}

// run.json's counts of the boxes stage (BoxesCounts: the documented fallbacks) and what was
// learned of the log's sizes.
void write_counts(const boxes::AssembledTracks& assembled,
                  const boxes::BoxesResult& result,
                  std::map<std::string, double>& counts) {
    const boxes::BoxesCounts& c = result.counts;
    counts["object_points"] = static_cast<double>(assembled.object_points);
    counts["tracks"] = static_cast<double>(c.tracks);
    counts["static_tracks"] = static_cast<double>(c.static_tracks);
    counts["dynamic_tracks"] = static_cast<double>(c.dynamic_tracks);
    counts["boxes"] = static_cast<double>(c.boxes);
    counts["single_frame_tracks"] = static_cast<double>(c.single_frame_tracks);
    counts["few_point_fits"] = static_cast<double>(c.few_point_fits);
    counts["collinear_fits"] = static_cast<double>(c.collinear_fits);
    counts["no_ground_boxes"] = static_cast<double>(c.no_ground_boxes);
    counts["smoothing_outliers"] = static_cast<double>(c.smoothing_outliers);
    counts["completed_fits"] = static_cast<double>(c.completed_fits);
    counts["heading_without_motion"] = static_cast<double>(c.heading_without_motion);
    counts["stuff_instances"] = static_cast<double>(assembled.stuff_instances);
    counts["outlier_points"] = static_cast<double>(c.outlier_points);
    counts["unsupported_points"] = static_cast<double>(c.unsupported_points);
    counts["extended_boxes"] = static_cast<double>(c.extended_boxes);
    counts["clipped_top_fits"] = static_cast<double>(c.clipped_top_fits);
    counts["axis_from_view"] = static_cast<double>(c.axis_from_view);
    // What was learned of the log's sizes (boxes/learned_priors.hpp): per class with a prior,
    // the well-observed objects, whether the prior is the log's (1) or the table's (0), and the
    // prior in use.
    for (std::size_t k = 1; k < core::kNumClasses; ++k) {
        const boxes::LearnedClass& l = result.priors[k];
        if (!l.prior.valid()) continue;
        const std::string key =
            "prior." + std::string(core::class_name(static_cast<core::ClassId>(k)));
        counts[key + ".objects"] = static_cast<double>(l.objects);
        counts[key + ".learned"] = l.learned ? 1.0 : 0.0;
        counts[key + ".length_m"] = l.prior.length_m;
        counts[key + ".width_m"] = l.prior.width_m;
        counts[key + ".height_m"] = l.prior.height_m;
        counts[key + ".length_sd_m"] = l.prior.length_sd_m;
        counts[key + ".width_sd_m"] = l.prior.width_sd_m;
        counts[key + ".height_sd_m"] = l.prior.height_sd_m;
    }
}

class BoxesStage final : public Stage {
  public:
    std::string_view name() const override { return "boxes"; }
    std::vector<std::string> config_sections() const override { return {"boxes", "completion"}; }
    Json default_config() const override {
        return {{"boxes", boxes_config_json({})}, {"completion", completion_config_json({})}};
    }
    std::vector<std::filesystem::path> outputs(const core::SequenceInfo&) const override {
        return {"boxes.json"};
    }
    void run(StageContext& context) const override;
};

// The first pass over the frames: per frame the instance points (vehicle frame), the pose, the
// ground grid and the beam elevations. Frames are read in parallel into their own slots, then
// merged in frame order (thread-count independent; so is the error reported when several frames
// are bad: the lowest one's).
struct FirstPass {
    std::vector<boxes::FrameInstances> data;
    std::vector<boxes::FrameContext> frames;
    std::vector<ground::GroundModel> level_grounds;  // boxes.level_poses only
};
FirstPass read_frames(const StageContext& context,
                      const std::filesystem::path& points_dir,
                      const boxes::BoxesConfig& config,
                      bool levelling) {
    const io::SequenceReader& sequence = context.sequence;
    const core::SequenceInfo& info = sequence.info();
    const std::size_t n = info.frame_count;
    FirstPass r{std::vector<boxes::FrameInstances>(n), std::vector<boxes::FrameContext>(n),
                std::vector<ground::GroundModel>(levelling ? n : 0)};
    const Eigen::Vector3d sensor = info.lidars.empty()
                                       ? Eigen::Vector3d::Zero()
                                       : info.lidars[0].T_vehicle_lidar.translation();
    // Each LiDAR's beam table where sequence.json has one (radians, as boxes/beams.hpp).
    std::vector<std::vector<double>> tables_rad;
    for (const core::LidarSensor& lidar : info.lidars) {
        tables_rad.emplace_back();
        for (const double deg : lidar.beam_elevations_deg)
            tables_rad.back().push_back(deg * std::numbers::pi / 180.0);
    }
    ProgressBar progress("boxes: read", n, context.show_progress);
    for_frames(n, &progress, [&](std::size_t i) {
        std::vector<core::PointXYZI> cloud;
        boxes::FrameContext& f = r.frames[i];
        for (std::size_t l = 0; l < info.lidars.size(); ++l) {
            const core::PointCloud c = sequence.read_lidar(i, l);
            cloud.insert(cloud.end(), c.points.begin(), c.points.end());
            // Each LiDAR's beams from its own returns and its table (boxes/beams.hpp).
            const core::SE3& T = info.lidars[l].T_vehicle_lidar;
            f.lidars.push_back(boxes::lidar_beams(c.points, T, config.beams, tables_rad[l]));
        }
        const std::filesystem::path label_file = points_dir / (io::frame_stem(i) + ".bin");
        if (!std::filesystem::exists(label_file))
            throw io::InputError(label_file, "missing: the lift stage's labels of frame " +
                                                 std::to_string(i) + " (run the lift stage first)");
        const std::vector<core::PointLabel> labels =
            io::read_point_labels(label_file, cloud.size());
        r.data[i] = boxes::group_instances(cloud, labels);
        f.T_world_vehicle = sequence.poses()[i].T_world_vehicle;
        f.timestamp_s = sequence.poses()[i].timestamp_s;
        f.sensor_vehicle = sensor;
        f.ground = ground::build_ground_model(cloud, labels, config.ground);
        if (levelling) r.level_grounds[i] = ground::build_level_ground(cloud, labels, {});
        // Every frame's context is kept until the tracks are boxed: keep only the heights that
        // boxes reads (ground_height_m), not the model's 5 bytes a cell of build evidence.
        // (Move-assigned: `= {}` would keep the capacity.)
        f.ground.kept = std::vector<std::uint8_t>();
        f.ground.candidate_m = std::vector<float>();
        // How far each cell's ground evidence lies, and its height's spread, are read only by the
        // beam-interval bottom.
        if (!config.bottom_beam_interval) {
            f.ground.fill_radius_cells = std::vector<std::uint8_t>();
            f.ground.fill_sd_cm = std::vector<std::uint8_t>();
        }
    });
    progress.finish();
    return r;
}

// The second pass (boxes::BoxesInterpretation): each frame's returns read again and indexed for
// the extensions, a block of frames in parallel, handed over in frame order; the interpretation
// holds a bounded window of them, not every frame's (docs/batch.md "Memory per job"). Every
// return counts, labelled or not: restricted to returns of no instance the extensions measured
// worse (ideal 2D: vehicle AP 86.1 against 87.2), the labels of other tracks being wrong in the
// very frames the extension fills.
void add_returns(const StageContext& context, boxes::BoxesInterpretation& interpretation) {
    const io::SequenceReader& sequence = context.sequence;
    const core::SequenceInfo& info = sequence.info();
    const std::size_t n = info.frame_count;
    const std::size_t block = boxes::BoxesInterpretation::kBlockFrames;
    std::vector<boxes::ObstacleIndex> read(block);
    ProgressBar progress("boxes: extend", n, context.show_progress);
    for (std::size_t first = 0; first < n; first += block) {
        const std::size_t count = std::min(block, n - first);
        for_frames(
            count, &progress,
            [&](std::size_t i) {
                read[i - first] = boxes::ObstacleIndex(sequence.read_points(i), {});
            },
            first);
        for (std::size_t k = 0; k < count; ++k)
            interpretation.add_returns(first + k, std::move(read[k]));
    }
    progress.finish();
}

void BoxesStage::run(StageContext& context) const {
    const BoxesStageKeys keys = boxes_stage_keys_from(context.config);
    const std::filesystem::path points_dir = labels_dir(context, keys.labels);
    const boxes::BoxesConfig config = boxes_config_from(context.config);
    const PoseLevelling levelling = keys.level_poses;
    const completion::CompletionConfig completion_config = completion_config_from(context.config);
    std::unique_ptr<completion::PointCompleter> completer;
    try {
        completer = completion::make_completer(completion_config);
    } catch (const std::invalid_argument& e) {
        throw io::InputError("config", e.what());
    }

    FirstPass pass = read_frames(context, points_dir, config, levelling != PoseLevelling::kOff);
    std::vector<boxes::FrameContext>& frames = pass.frames;
    std::vector<core::SE3> original_poses;
    if (levelling != PoseLevelling::kOff)
        original_poses = level_frame_poses(pass.level_grounds, frames, context.counts);
    pass.level_grounds = std::vector<ground::GroundModel>();

    // Tracks: one per instance id, frames in order, class = majority over its points' thing
    // classes (boxes/track_assembly.hpp). Boxed in their own frames, then extended into the
    // others as the second pass reads them.
    boxes::AssembledTracks assembled = boxes::assemble_tracks(pass.data);
    boxes::BoxesInterpretation interpretation(std::move(assembled.tracks), frames, config,
                                              *completer);
    // What the second pass does not read: the grounds and the beams.
    for (boxes::FrameContext& f : frames) {
        f.ground = ground::GroundModel();
        f.lidars = std::vector<boxes::LidarBeams>();
    }
    if (interpretation.needs_returns()) add_returns(context, interpretation);
    boxes::BoxesResult result = interpretation.finish();
    if (levelling == PoseLevelling::kFuse && !original_poses.empty()) {
        std::vector<core::SE3> used;
        for (const boxes::FrameContext& f : frames)
            used.push_back(f.T_world_vehicle);
        boxes::reexpress_boxes(result.tracks, used, original_poses);
    }
    io::write_boxes(context.run_dir / "boxes.json", result.tracks);

    write_counts(assembled, result, context.counts);
}

}  // namespace

std::unique_ptr<Stage> make_boxes_stage() {
    return std::make_unique<BoxesStage>();
}

}  // namespace zopp::pipeline
