// SPDX-License-Identifier: MIT
// The boxes and completion stages' settings: config JSON to the stages' structs and back (the
// translation the run fingerprint and run.json record).
#include <cmath>
#include <numbers>
#include <string>

#include "zopp/pipeline/stages/boxes_stage.hpp"
#include "zopp/pipeline/stages/boxes_stage_detail.hpp"

namespace zopp::pipeline {

namespace {

using Json = nlohmann::json;
using boxes_stage_detail::bad;
using boxes_stage_detail::read;
using boxes_stage_detail::section_of;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// The boxes section's "motion" (paper 3.3's motion state) and "smoothing" subsections.
void read_motion_and_smoothing(const Json& s, boxes::BoxesConfig& c) {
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
}

}  // namespace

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
        {"ground_seen_radius_m", c.ground.seen_radius_m},
        {"body_clearance_m", c.body_clearance_m},
        {"bottom_beam_interval", c.bottom_beam_interval},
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
    read(s, "ground_seen_radius_m", c.ground.seen_radius_m);
    read(s, "body_clearance_m", c.body_clearance_m);
    read(s, "bottom_beam_interval", c.bottom_beam_interval);
    if (!(c.body_clearance_m >= 0.0)) bad("boxes.body_clearance_m", "must be >= 0");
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
    read_motion_and_smoothing(s, c);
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
