// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/boxes_stage.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <span>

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
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

[[noreturn]] void bad(const std::string& key, const std::string& problem) {
    throw io::InputError("config", key + ": " + problem);
}

template <typename T>
void read(const Json& section, const char* key, T& value) {
    if (section.is_object() && section.contains(key)) value = section.at(key).get<T>();
}

Json section_of(const Json& config, const char* name) {
    return config.is_object() && config.contains(name) ? config.at(name) : Json::object();
}

// Where the per-point labels come from (boxes.labels): "run", the lift stage's RUN/points; or
// "truth", the sequence's truth labels SEQ/gt/points (lidarseg, or the points inside the truth
// boxes: formats.md), which measures the boxes stage alone (docs/boxes.md).
std::filesystem::path labels_dir(const StageContext& context) {
    std::string labels = "run";
    read(section_of(context.config, "boxes"), "labels", labels);
    if (labels == "truth") {
        const std::filesystem::path dir = context.sequence.path() / "gt" / "points";
        if (!std::filesystem::is_directory(dir))
            throw io::InputError(dir,
                                 "missing: boxes.labels=truth reads the sequence's truth point "
                                 "labels (this sequence has none)");
        return dir;
    }
    if (labels != "run") bad("boxes.labels", "unknown source '" + labels + "' (run or truth)");
    const std::filesystem::path dir = context.run_dir / "points";
    if (!std::filesystem::is_directory(dir))
        throw io::InputError(dir,
                             "missing: the boxes stage reads the lift stage's "
                             "per-point labels (run the lift stage first)");
    return dir;
}

// Poses with a poor z (boxes.level_poses; docs/boxes.md "Poses with a poor z"): nuScenes ego
// poses have z = 0 and keep the road's pitch, so a static object fused in the world smears
// vertically. "fuse": the frames are registered through their ground (ground/pose_level.hpp)
// for the interpretation, and the boxes are written through the log's own poses, the world its
// truth and every consumer use; "full": written through the levelled poses too; "off".
enum class PoseLevelling { kOff, kFuse, kFull };

PoseLevelling pose_levelling_of(const Json& config) {
    std::string mode = "off";
    read(section_of(config, "boxes"), "level_poses", mode);
    if (mode == "off") return PoseLevelling::kOff;
    if (mode == "fuse") return PoseLevelling::kFuse;
    if (mode == "full") return PoseLevelling::kFull;
    bad("boxes.level_poses", "unknown mode '" + mode + "' (off, fuse or full)");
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

void BoxesStage::run(StageContext& context) const {
    const io::SequenceReader& sequence = context.sequence;
    const core::SequenceInfo& info = sequence.info();
    const std::filesystem::path points_dir = labels_dir(context);
    const boxes::BoxesConfig config = boxes_config_from(context.config);
    const PoseLevelling levelling = pose_levelling_of(context.config);
    const completion::CompletionConfig completion_config = completion_config_from(context.config);
    std::unique_ptr<completion::PointCompleter> completer;
    try {
        completer = completion::make_completer(completion_config);
    } catch (const std::invalid_argument& e) {
        throw io::InputError("config", e.what());
    }

    // Per frame: the instance points (vehicle frame) and the ground grid. Frames are read in
    // parallel into their own slots, then merged in frame order (thread-count independent; so
    // is the error reported when several frames are bad: the lowest one's).
    const std::size_t n = info.frame_count;
    std::vector<boxes::FrameInstances> data(n);
    std::vector<boxes::FrameContext> frames(n);
    std::vector<ground::GroundModel> level_grounds(levelling == PoseLevelling::kOff ? 0 : n);
    const Eigen::Vector3d sensor = info.lidars.empty()
                                       ? Eigen::Vector3d::Zero()
                                       : info.lidars[0].T_vehicle_lidar.translation();
    ProgressBar progress("boxes: read", n, context.show_progress);
    for_frames(n, &progress, [&](std::size_t i) {
        std::vector<core::PointXYZI> cloud;
        boxes::FrameContext& f = frames[i];
        for (std::size_t l = 0; l < info.lidars.size(); ++l) {
            const core::PointCloud c = sequence.read_lidar(i, l);
            cloud.insert(cloud.end(), c.points.begin(), c.points.end());
            // Each LiDAR's beam elevations from its own returns (boxes/beams.hpp).
            const core::SE3& T = info.lidars[l].T_vehicle_lidar;
            f.lidars.push_back({T, boxes::estimate_beam_elevations(c.points, T, config.beams)});
        }
        const std::filesystem::path label_file = points_dir / (io::frame_stem(i) + ".bin");
        if (!std::filesystem::exists(label_file))
            throw io::InputError(label_file, "missing: the lift stage's labels of frame " +
                                                 std::to_string(i) + " (run the lift stage first)");
        const std::vector<core::PointLabel> labels =
            io::read_point_labels(label_file, cloud.size());
        data[i] = boxes::group_instances(cloud, labels);
        f.T_world_vehicle = sequence.poses()[i].T_world_vehicle;
        f.timestamp_s = sequence.poses()[i].timestamp_s;
        f.sensor_vehicle = sensor;
        f.ground = ground::build_ground_model(cloud, labels, config.ground);
        if (!level_grounds.empty())
            level_grounds[i] = ground::build_level_ground(cloud, labels, {});
        // Every frame's context is kept until the tracks are boxed: keep only the heights that
        // boxes reads (ground_height_m), not the model's 5 bytes a cell of build evidence.
        // (Move-assigned: `= {}` would keep the capacity.)
        f.ground.kept = std::vector<std::uint8_t>();
        f.ground.candidate_m = std::vector<float>();
        // Every return counts, labelled or not: restricted to returns of no instance the
        // extensions measured worse (ideal 2D: vehicle AP 86.1 against 87.2), the labels of other
        // tracks being wrong in the very frames the extension fills.
        if (config.static_extend || config.dynamic_extend_frames > 0)
            f.obstacles = boxes::ObstacleIndex(cloud, {});
    });
    progress.finish();
    std::vector<core::SE3> original_poses;
    if (levelling != PoseLevelling::kOff)
        original_poses = level_frame_poses(level_grounds, frames, context.counts);

    // Tracks: one per instance id, frames in order, class = majority over its points' thing
    // classes (boxes/track_assembly.hpp).
    const boxes::AssembledTracks assembled = boxes::assemble_tracks(data);
    boxes::BoxesResult result =
        boxes::interpret_boxes(assembled.tracks, frames, config, *completer);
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

Json boxes_config_json(const boxes::BoxesConfig& c) {
    return {
        {"labels", "run"},
        {"level_poses", "off"},
        {"criterion", std::string(boxes::criterion_name(c.lshape.criterion))},
        {"angle_step_deg", c.lshape.angle_step_rad * kDegPerRad},
        {"closeness_d0_m", c.lshape.closeness_d0_m},
        {"fps_points", c.fps_points},
        {"initial_fit_max_points", c.initial_fit_max_points},
        {"support_voxel_m", c.support_voxel_m},
        {"static_extend", c.static_extend},
        {"extend_margin_m", c.extend_margin_m},
        {"dynamic_extend_frames", c.dynamic_extend_frames},
        {"dynamic_extend_score", c.dynamic_extend_score},
        {"dynamic_search_margin_m", c.dynamic_search_margin_m},
        {"direction_from_icp", c.direction_from_icp},
        {"learn_priors", c.learning.enabled},
        {"learn_min_objects", c.learning.min_objects},
        {"extend_min_points", c.extend_min_points},
        {"extend_clearance_m", c.extend_clearance_m},
        {"support_min_frames", c.support_min_frames},
        {"outlier_trim_fraction", c.outlier_trim_fraction},
        {"outlier_margin_m", c.outlier_margin_m},
        {"outlier_gap_m", c.outlier_gap_m},
        {"cluster_gap_m", c.cluster_gap_m},
        {"anchor_quantile", c.anchor_quantile},
        {"min_fit_points", c.min_fit_points},
        {"min_size_m", c.min_size_m},
        {"ground_snap_m", c.ground_snap_m},
        {"ground_cell_m", c.ground.cell_m},
        {"ground_max_slope", c.ground.max_slope},
        {"ground_inlier_tol_m", c.ground.inlier_tol_m},
        {"heading_min_speed_mps", c.heading_min_speed_mps},
        {"max_yaw_from_motion_deg", c.max_yaw_from_motion_rad * kDegPerRad},
        {"score_points_scale", c.score_points_scale},
        {"score_frames_scale", c.score_frames_scale},
        {"motion",
         {{"static_max_displacement_m", c.motion.static_max_displacement_m},
          {"static_max_smear_m", c.motion.static_max_smear_m},
          {"icp_points", c.motion.icp_points},
          {"icp_iterations", c.motion.icp_iterations},
          {"icp_max_pair_m", c.motion.icp_max_pair_m},
          {"icp_min_points", c.motion.icp_min_points},
          {"icp_keep_fraction", c.motion.icp_keep_fraction},
          {"step_median_half_window", c.motion.step_median_half_window}}},
        {"smoothing",
         {{"linear_fit_half_window", c.smoothing.linear_fit_half_window},
          {"linear_fit_outlier_m", c.smoothing.linear_fit_outlier_m},
          {"process_accel_mps2", c.smoothing.process_accel_mps2},
          {"measurement_sigma_m", c.smoothing.measurement_sigma_m}}},
    };
}

Json completion_config_json(const completion::CompletionConfig& c) {
    Json priors = Json::object();
    for (std::size_t k = 1; k < core::kNumClasses; ++k) {
        const auto id = static_cast<core::ClassId>(k);
        if (!core::is_thing(id) || !c.priors[k].valid()) continue;
        priors[std::string(core::class_name(id))] = {c.priors[k].length_m, c.priors[k].width_m,
                                                     c.priors[k].height_m};
    }
    return {{"enabled", c.enabled},
            {"method", c.method},
            {"mirror_long_axis", c.mirror_long_axis},
            {"mirror_short_axis", c.mirror_short_axis},
            {"use_size_priors", c.use_size_priors},
            {"prior_fraction", c.prior_fraction},
            {"priors", priors}};
}

boxes::BoxesConfig boxes_config_from(const Json& config) {
    boxes::BoxesConfig c;
    const Json s = section_of(config, "boxes");
    std::string criterion(boxes::criterion_name(c.lshape.criterion));
    read(s, "criterion", criterion);
    const auto parsed = boxes::criterion_from_name(criterion);
    if (!parsed)
        bad("boxes.criterion",
            "unknown criterion '" + criterion + "' (area, closeness or variance)");
    c.lshape.criterion = *parsed;
    double step_deg = c.lshape.angle_step_rad * kDegPerRad;
    read(s, "angle_step_deg", step_deg);
    if (!(step_deg >= 0.01 && step_deg <= 45.0))
        bad("boxes.angle_step_deg", "must be in [0.01, 45]");
    c.lshape.angle_step_rad = step_deg / kDegPerRad;
    read(s, "closeness_d0_m", c.lshape.closeness_d0_m);
    read(s, "fps_points", c.fps_points);
    if (c.fps_points < 4) bad("boxes.fps_points", "must be at least 4");
    read(s, "initial_fit_max_points", c.initial_fit_max_points);
    read(s, "support_voxel_m", c.support_voxel_m);
    read(s, "static_extend", c.static_extend);
    read(s, "extend_margin_m", c.extend_margin_m);
    read(s, "dynamic_extend_frames", c.dynamic_extend_frames);
    read(s, "dynamic_extend_score", c.dynamic_extend_score);
    read(s, "dynamic_search_margin_m", c.dynamic_search_margin_m);
    read(s, "direction_from_icp", c.direction_from_icp);
    read(s, "learn_priors", c.learning.enabled);
    read(s, "learn_min_objects", c.learning.min_objects);
    read(s, "extend_min_points", c.extend_min_points);
    read(s, "extend_clearance_m", c.extend_clearance_m);
    read(s, "support_min_frames", c.support_min_frames);
    if (!(c.support_voxel_m >= 0.0)) bad("boxes.support_voxel_m", "must be >= 0 (0: off)");
    read(s, "outlier_trim_fraction", c.outlier_trim_fraction);
    if (!(c.outlier_trim_fraction >= 0.0 && c.outlier_trim_fraction < 0.5))
        bad("boxes.outlier_trim_fraction", "must be in [0, 0.5)");
    read(s, "outlier_margin_m", c.outlier_margin_m);
    read(s, "outlier_gap_m", c.outlier_gap_m);
    if (!(c.outlier_gap_m >= 0.0)) bad("boxes.outlier_gap_m", "must be >= 0 (0: plain quantiles)");
    read(s, "cluster_gap_m", c.cluster_gap_m);
    read(s, "anchor_quantile", c.anchor_quantile);
    if (!(c.anchor_quantile >= 0.0 && c.anchor_quantile <= 1.0))
        bad("boxes.anchor_quantile", "must be in [0, 1]");
    read(s, "min_fit_points", c.min_fit_points);
    read(s, "min_size_m", c.min_size_m);
    if (!(c.min_size_m > 0.0)) bad("boxes.min_size_m", "must be positive");
    read(s, "ground_snap_m", c.ground_snap_m);
    read(s, "ground_cell_m", c.ground.cell_m);
    if (!(c.ground.cell_m >= 0.1)) bad("boxes.ground_cell_m", "must be at least 0.1");
    read(s, "ground_max_slope", c.ground.max_slope);
    read(s, "ground_inlier_tol_m", c.ground.inlier_tol_m);
    if (!(c.ground.max_slope >= 0.0 && c.ground.inlier_tol_m >= 0.0))
        bad("boxes.ground_max_slope", "ground slope and tolerance must be >= 0");
    read(s, "heading_min_speed_mps", c.heading_min_speed_mps);
    double max_yaw_deg = c.max_yaw_from_motion_rad * kDegPerRad;
    read(s, "max_yaw_from_motion_deg", max_yaw_deg);
    c.max_yaw_from_motion_rad = max_yaw_deg / kDegPerRad;
    read(s, "score_points_scale", c.score_points_scale);
    read(s, "score_frames_scale", c.score_frames_scale);
    if (!(c.score_points_scale > 0.0 && c.score_frames_scale > 0.0))
        bad("boxes.score_points_scale", "score scales must be positive");
    const Json m = section_of(s, "motion");
    read(m, "static_max_displacement_m", c.motion.static_max_displacement_m);
    read(m, "static_max_smear_m", c.motion.static_max_smear_m);
    read(m, "icp_points", c.motion.icp_points);
    read(m, "icp_iterations", c.motion.icp_iterations);
    read(m, "icp_max_pair_m", c.motion.icp_max_pair_m);
    read(m, "icp_min_points", c.motion.icp_min_points);
    read(m, "icp_keep_fraction", c.motion.icp_keep_fraction);
    if (!(c.motion.icp_keep_fraction > 0.0 && c.motion.icp_keep_fraction <= 1.0))
        bad("boxes.motion.icp_keep_fraction", "must be in (0, 1]");
    read(m, "step_median_half_window", c.motion.step_median_half_window);
    if (c.motion.icp_points < 1) bad("boxes.motion.icp_points", "must be at least 1");
    const Json sm = section_of(s, "smoothing");
    read(sm, "linear_fit_half_window", c.smoothing.linear_fit_half_window);
    read(sm, "linear_fit_outlier_m", c.smoothing.linear_fit_outlier_m);
    read(sm, "process_accel_mps2", c.smoothing.process_accel_mps2);
    read(sm, "measurement_sigma_m", c.smoothing.measurement_sigma_m);
    if (!(c.smoothing.measurement_sigma_m > 0.0 && c.smoothing.process_accel_mps2 > 0.0))
        bad("boxes.smoothing", "noise levels must be positive");
    c.priors = completion_config_from(config).priors;
    return c;
}

completion::CompletionConfig completion_config_from(const Json& config) {
    completion::CompletionConfig c;
    const Json s = section_of(config, "completion");
    read(s, "enabled", c.enabled);
    read(s, "method", c.method);
    read(s, "mirror_long_axis", c.mirror_long_axis);
    read(s, "mirror_short_axis", c.mirror_short_axis);
    read(s, "use_size_priors", c.use_size_priors);
    read(s, "prior_fraction", c.prior_fraction);
    if (!(c.prior_fraction > 0.0 && c.prior_fraction <= 2.0))
        bad("completion.prior_fraction", "must be in (0, 2]");
    const Json priors = section_of(s, "priors");
    for (const auto& [name, value] : priors.items()) {
        const auto id = core::class_from_name(name);
        if (!id || !core::is_thing(*id)) bad("completion.priors." + name, "not a thing class");
        if (!value.is_array() || value.size() != 3)
            bad("completion.priors." + name, "expected [length, width, height]");
        const completion::SizePrior p{value[0].get<double>(), value[1].get<double>(),
                                      value[2].get<double>()};
        if (!(p.length_m > 0.0 && p.width_m > 0.0 && p.height_m > 0.0))
            bad("completion.priors." + name, "sizes must be positive");
        c.priors[static_cast<std::size_t>(*id)] = p;
    }
    return c;
}

}  // namespace zopp::pipeline
