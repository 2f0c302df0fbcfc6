// SPDX-License-Identifier: MIT
// The boxes and completion stages' settings (pipeline/config_table.hpp): each key is named once,
// in a table per section, from which the JSON both ways (what the run fingerprint and run.json
// record) and the tables of docs/boxes.md are generated; the values' ranges are checked after
// reading.
#include <string>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/config_table.hpp"
#include "zopp/pipeline/stages/boxes_stage.hpp"

namespace zopp::pipeline {

namespace {

using Json = nlohmann::json;

// One error line naming the config key: "config: boxes.KEY: PROBLEM".
[[noreturn]] void bad(const std::string& key, const std::string& problem) {
    throw io::InputError("config", key + ": " + problem);
}

// The boxes section: the stage's own keys, then the library's (boxes::BoxesConfig).
struct BoxesSection {
    BoxesStageKeys stage;
    boxes::BoxesConfig boxes;
};

constexpr EnumNames<LabelSource, 2> kLabelNames{
    {{"run", LabelSource::kRun}, {"truth", LabelSource::kTruth}}};
constexpr EnumNames<PoseLevelling, 3> kLevellingNames{
    {{"off", PoseLevelling::kOff}, {"fuse", PoseLevelling::kFuse}, {"full", PoseLevelling::kFull}}};
constexpr EnumNames<boxes::LShapeCriterion, 3> kCriterionNames{
    {{"area", boxes::LShapeCriterion::kArea},
     {"closeness", boxes::LShapeCriterion::kCloseness},
     {"variance", boxes::LShapeCriterion::kVariance}}};

// The fit, extension, trim and cluster keys of boxes::BoxesConfig, in the docs table's order
// (for_each_key(BoxesSection&) below visits them between the stage's keys and the rest).
template <typename Visit>
void for_each_fit_key(boxes::BoxesConfig& c, Visit&& visit) {
    visit("criterion", c.lshape.criterion, kCriterionNames, "L-shape criterion");
    visit("angle_step_deg", Degrees{c.lshape.angle_step_rad}, "L-shape yaw step, in [0.01, 45]");
    visit("closeness_d0_m", c.lshape.closeness_d0_m, "closeness floor d0");
    visit("fps_points", c.fps_points,
          "farthest-point samples per fit (clouds up to twice this are kept whole; >= 4)");
    visit("initial_fit_max_points", c.initial_fit_max_points,
          "stride-subsample bigger aggregates first");
    visit("support_voxel_m", c.support_voxel_m, "static multi-frame support filter voxel (0: off)");
    visit("support_min_frames", c.support_min_frames, "frames a support voxel needs");
    visit("static_extend", c.static_extend, "static extension into frames without track points");
    visit("extend_margin_m", c.extend_margin_m,
          "both extensions: returns within this of the footprint count");
    visit("dynamic_extend_frames", c.dynamic_extend_frames,
          "dynamic extension: frames each way (0: off, gaps too)");
    visit("dynamic_extend_score", c.dynamic_extend_score, "dynamic extension: score factor");
    visit("dynamic_search_margin_m", c.dynamic_search_margin_m,
          "dynamic extension: how far around the prediction its returns are looked for");
    visit("direction_from_icp", c.direction_from_icp,
          "vehicles' direction of travel also from the ICP steps");
    visit("learn_priors", c.learning.enabled,
          "size priors learned from the log's well-observed objects");
    visit("learn_min_objects", c.learning.min_objects,
          "fewer well-observed objects of a class: the table's spread");
    visit("extend_min_points", c.extend_min_points, "both extensions: returns needed");
    visit("extend_clearance_m", c.extend_clearance_m,
          "both extensions: returns this far above the bottom count");
    visit("outlier_trim_fraction", c.outlier_trim_fraction,
          "static initial box between these quantiles, in [0, 0.5)");
    visit("outlier_margin_m", c.outlier_margin_m, "margin of that box");
    visit("outlier_gap_m", c.outlier_gap_m,
          "the trim's bounds move back out over points within this gap of the body (0: plain "
          "quantiles)");
    visit("cluster_gap_m", c.cluster_gap_m, "per-frame largest-cluster cell size");
    visit("anchor_quantile", c.anchor_quantile, "anchor size quantile of the initial boxes");
    visit("min_fit_points", c.min_fit_points, "fewer: few-point fallback");
}

template <typename Visit>
void for_each_key(BoxesSection& s, Visit&& visit) {
    visit("labels", s.stage.labels, kLabelNames,
          "where the per-point labels come from: `run` (RUN/points, the lift stage's) or `truth` "
          "(SEQ/gt/points)");
    visit("level_poses", s.stage.level_poses, kLevellingNames,
          "poses with a poor z (\"Poses with a poor z\"): `off`; `full`, the frames registered "
          "through their ground for the whole interpretation, boxes written through the levelled "
          "poses; `fuse`, levelled for the interpretation, boxes written through the log's poses");
    boxes::BoxesConfig& c = s.boxes;
    for_each_fit_key(c, visit);
    visit("read_beams_above", c.beams.read_above,
          "read what the beams above an object's highest return sent back in its direction "
          "(\"Height (session 7)\"); off: the next beam above is the ceiling");
    visit("min_size_m", c.min_size_m, "floor of every dimension");
    visit("ground_snap_m", c.ground_snap_m, "bottom snaps to ground within this");
    visit("bottom_beam_interval", c.bottom_beam_interval,
          "where the ground under a box was not seen, the bottom is the ground height's prior "
          "truncated to the beam interval (\"Session 8: the bottom between the plane and the "
          "beams\")");
    visit("ground_seen_radius_m", c.ground.seen_radius_m,
          "the ground counts as seen when the model's plane came from kept cells this close "
          "(`ground::GroundConfig::seen_radius_m`)");
    visit("body_clearance_m", c.body_clearance_m,
          "a body's lowest edge above the road: the beam below the lowest return may pass under "
          "it");
    visit("ground_cell_m", c.ground.cell_m,
          "the ground model under the boxes (zopp::ground, docs/lift.md): cell side, >= 0.1");
    visit("ground_max_slope", c.ground.max_slope, "its steepest grade, rise over run");
    visit("ground_inlier_tol_m", c.ground.inlier_tol_m,
          "how far above its envelope a cell still counts as ground");
    visit("heading_min_speed_mps", c.heading_min_speed_mps,
          "slower frames take the nearest moving frame's heading");
    visit("max_yaw_from_motion_deg", Degrees{c.max_yaw_from_motion_rad},
          "dynamic fits: yaw farther from the motion is replaced by it");
    visit("score_points_scale", c.score_points_scale,
          "score = (1 - e^(-points/this)) (1 - e^(-frames/score_frames_scale))");
    visit("score_frames_scale", c.score_frames_scale, "see score_points_scale");
    visit("cluster_face_angle_deg", Degrees{c.cluster_face_angle_rad},
          "the largest-cluster cells grow along the line of sight to range x beam step / "
          "tan(this), where successive beams land on a body rising at this angle (\"Session "
          "8\"; 0: square cells)");
    visit("cluster_hidden_fraction", c.cluster_hidden_fraction,
          "... up to this fraction of the class's prior length, the most of a body a ring passes "
          "over between two faces (0: no cap)");
    visit("ground_plane_sd_m", c.ground.plane_sd_m,
          "the ground height's spread where its plane fits its cells (\"Session 8: the bottom "
          "between the plane and the beams\")");
    visit("ground_grade_sd", c.ground.grade_sd,
          "the ground height's spread per metre from its cells' centroid (a grade change, rise "
          "over run)");
}

template <typename Visit>
void for_each_key(boxes::MotionConfig& c, Visit&& visit) {
    visit("static_max_displacement_m", c.static_max_displacement_m,
          "dynamic above this path displacement (and the smear)");
    visit("static_max_smear_m", c.static_max_smear_m,
          "dynamic above this smear (and the displacement; 0: ICP alone)");
    visit("icp_points", c.icp_points, "farthest-point sample per frame for the ICP (>= 1)");
    visit("icp_iterations", c.icp_iterations, "ICP iterations");
    visit("icp_max_pair_m", c.icp_max_pair_m, "nearest-neighbour pairs farther apart are not used");
    visit("icp_min_points", c.icp_min_points, "sparser frames are left out of the ICP chain");
    visit("icp_keep_fraction", c.icp_keep_fraction, "trimmed ICP: the closest pairs used, (0, 1]");
    visit("step_median_half_window", c.step_median_half_window, "median filter of the ICP steps");
}

template <typename Visit>
void for_each_key(boxes::SmoothingConfig& c, Visit&& visit) {
    visit("linear_fit_half_window", c.linear_fit_half_window, "frames each side of the line fit");
    visit("linear_fit_outlier_m", c.linear_fit_outlier_m,
          "a centre this far off the local line is replaced");
    visit("process_accel_mps2", c.process_accel_mps2,
          "Kalman: white-acceleration noise of the constant-velocity model");
    visit("measurement_sigma_m", c.measurement_sigma_m, "Kalman: per-frame centre noise");
}

// The completion section's scalar keys; its priors table is read apart (read_priors).
template <typename Visit>
void for_each_key(completion::CompletionConfig& c, Visit&& visit) {
    visit("enabled", c.enabled, "shape completion of partial views (paper 3.3)");
    visit("method", c.method, "`geometric`, the only one");
    visit("mirror_long_axis", c.mirror_long_axis, "left-right symmetry about the long axis");
    visit("mirror_short_axis", c.mirror_short_axis,
          "front-back symmetry, placed with the prior length");
    visit("use_size_priors", c.use_size_priors, "place the mirror axes with the class priors");
    visit("prior_fraction", c.prior_fraction,
          "completed extent = this fraction of the prior, in (0, 2]");
}

constexpr auto kKeys = [](auto& c, auto&& visit) { for_each_key(c, visit); };

void check_ranges(const boxes::BoxesConfig& c) {
    auto require = [](bool ok, const char* key, const char* what) {
        if (!ok) bad(std::string("boxes.") + key, what);
    };
    const double step_deg = c.lshape.angle_step_rad * config_table_detail::kDegPerRad;
    require(step_deg >= 0.01 && step_deg <= 45.0, "angle_step_deg", "must be in [0.01, 45]");
    require(c.fps_points >= 4, "fps_points", "must be at least 4");
    require(c.support_voxel_m >= 0.0, "support_voxel_m", "must be >= 0 (0: off)");
    require(c.outlier_trim_fraction >= 0.0 && c.outlier_trim_fraction < 0.5,
            "outlier_trim_fraction", "must be in [0, 0.5)");
    require(c.outlier_gap_m >= 0.0, "outlier_gap_m", "must be >= 0 (0: plain quantiles)");
    require(c.anchor_quantile >= 0.0 && c.anchor_quantile <= 1.0, "anchor_quantile",
            "must be in [0, 1]");
    require(c.min_size_m > 0.0, "min_size_m", "must be positive");
    require(c.body_clearance_m >= 0.0, "body_clearance_m", "must be >= 0");
    require(c.ground.cell_m >= 0.1, "ground_cell_m", "must be at least 0.1");
    require(c.ground.max_slope >= 0.0 && c.ground.inlier_tol_m >= 0.0, "ground_max_slope",
            "ground slope and tolerance must be >= 0");
    require(c.score_points_scale > 0.0 && c.score_frames_scale > 0.0, "score_points_scale",
            "score scales must be positive");
    require(c.motion.icp_keep_fraction > 0.0 && c.motion.icp_keep_fraction <= 1.0,
            "motion.icp_keep_fraction", "must be in (0, 1]");
    require(c.motion.icp_points >= 1, "motion.icp_points", "must be at least 1");
    require(c.smoothing.measurement_sigma_m > 0.0 && c.smoothing.process_accel_mps2 > 0.0,
            "smoothing", "noise levels must be positive");
    const double face_deg = c.cluster_face_angle_rad * config_table_detail::kDegPerRad;
    require(face_deg >= 0.0 && face_deg < 90.0, "cluster_face_angle_deg",
            "must be in [0, 90) (0: square cells)");
    require(c.cluster_hidden_fraction >= 0.0 && c.cluster_hidden_fraction <= 1.0,
            "cluster_hidden_fraction", "must be in [0, 1]");
}

// completion.priors: {class: [length, width, height]} over the table's defaults.
void read_priors(const Json& section, completion::CompletionConfig& c) {
    const Json priors = section_of(section, "priors");  // held: items() refers into it
    for (const auto& [name, value] : priors.items()) {
        const auto id = core::class_from_name(name);
        if (!id || !core::is_thing(*id)) bad("completion.priors." + name, "not a thing class");
        if (!value.is_array() || value.size() != 3 ||
            !(value[0].is_number() && value[1].is_number() && value[2].is_number()))
            bad("completion.priors." + name, "expected [length, width, height]");
        const completion::SizePrior p{value[0].get<double>(), value[1].get<double>(),
                                      value[2].get<double>()};
        if (!(p.length_m > 0.0 && p.width_m > 0.0 && p.height_m > 0.0))
            bad("completion.priors." + name, "sizes must be positive");
        c.priors[static_cast<std::size_t>(*id)] = p;
    }
}

}  // namespace

Json boxes_config_json(const boxes::BoxesConfig& c) {
    Json section = config_to_json(BoxesSection{{}, c}, kKeys);
    section["motion"] = config_to_json(c.motion, kKeys);
    section["smoothing"] = config_to_json(c.smoothing, kKeys);
    return section;
}

Json completion_config_json(const completion::CompletionConfig& c) {
    Json priors = Json::object();
    for (std::size_t k = 1; k < core::kNumClasses; ++k) {
        const auto id = static_cast<core::ClassId>(k);
        if (!core::is_thing(id) || !c.priors[k].valid()) continue;
        priors[std::string(core::class_name(id))] = {c.priors[k].length_m, c.priors[k].width_m,
                                                     c.priors[k].height_m};
    }
    Json section = config_to_json(c, kKeys);
    section["priors"] = priors;
    return section;
}

BoxesStageKeys boxes_stage_keys_from(const Json& config) {
    BoxesSection s;
    read_config_keys(section_of(config, "boxes"), "boxes", s, kKeys);
    return s.stage;
}

boxes::BoxesConfig boxes_config_from(const Json& config) {
    BoxesSection s;
    const Json section = section_of(config, "boxes");
    read_config_keys(section, "boxes", s, kKeys);
    read_config_keys(section_of(section, "motion"), "boxes.motion", s.boxes.motion, kKeys);
    read_config_keys(section_of(section, "smoothing"), "boxes.smoothing", s.boxes.smoothing, kKeys);
    check_ranges(s.boxes);
    s.boxes.priors = completion_config_from(config).priors;
    return s.boxes;
}

completion::CompletionConfig completion_config_from(const Json& config) {
    completion::CompletionConfig c;
    const Json section = section_of(config, "completion");
    read_config_keys(section, "completion", c, kKeys);
    if (!(c.prior_fraction > 0.0 && c.prior_fraction <= 2.0))
        bad("completion.prior_fraction", "must be in (0, 2]");
    read_priors(section, c);
    return c;
}

std::string boxes_config_tables() {
    return "`boxes`:\n\n" + config_markdown_table<BoxesSection>(kKeys) + "\n`boxes.motion`:\n\n" +
           config_markdown_table<boxes::MotionConfig>(kKeys) + "\n`boxes.smoothing`:\n\n" +
           config_markdown_table<boxes::SmoothingConfig>(kKeys) + "\n`completion` (and `priors`, " +
           "below):\n\n" + config_markdown_table<completion::CompletionConfig>(kKeys);
}

}  // namespace zopp::pipeline
