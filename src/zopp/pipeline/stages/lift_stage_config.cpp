// SPDX-License-Identifier: MIT
// The lift section's keys (pipeline/config_table.hpp): JSON both ways and the table of
// docs/lift.md come from one table; the values' ranges are checked after reading.
#include <cmath>
#include <string>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/config_table.hpp"
#include "zopp/pipeline/stages/lift_stage.hpp"

namespace zopp::pipeline {
namespace {

using lift::LiftConfig;

constexpr EnumNames<lift::ClusterKeep, 2> kKeepNames{
    {{"largest", lift::ClusterKeep::kLargest}, {"all", lift::ClusterKeep::kAll}}};

template <typename Visit>
void for_each_key(LiftConfig& c, Visit&& visit) {
    visit("parallax_filter", c.parallax_filter, "run Algorithm 1 (false: the paper's \"before\")");
    visit("kernel_px", c.parallax.kernel_px, "kernel side k, pixels (paper appendix)");
    visit("step_h_px", c.parallax.step_h_px, "horizontal step s_h (paper appendix)");
    visit("step_v_px", c.parallax.step_v_px, "vertical step s_v (paper appendix)");
    visit("depth_ratio", c.parallax.depth_ratio, "theta (paper appendix)");
    visit("dbscan_filter", c.dbscan_filter, "DBSCAN noise filtering of each instance");
    visit("dbscan_eps_m", c.dbscan.eps_m,
          "DBSCAN radius, metres (the smallest: see `dbscan_eps_spacing`)");
    visit("dbscan_eps_spacing", c.dbscan_eps_spacing,
          "the radius follows the instance's own point spacing: max(`dbscan_eps_m`, this x a "
          "quantile of its points' (min_points-1)-th neighbour distances, `dbscan_eps_per_m` x "
          "range); 0 = off (see \"Issue 17\")");
    visit("dbscan_eps_quantile", c.dbscan_eps_quantile,
          "which quantile of those k-distances (the median), in [0, 1]");
    visit("dbscan_eps_per_m", c.dbscan_eps_per_m,
          "the older, sensor-specific range scaling (0.015 suited the synth 64-beam LiDAR); 0 = "
          "off");
    visit("dbscan_min_points", c.dbscan.min_points,
          "neighbourhood size (itself included) of a core point");
    visit("dbscan_keep", c.dbscan_keep, kKeepNames,
          "`all`: drop DBSCAN noise only; `largest`: keep the largest cluster only");
    visit("dbscan_keep_small", c.dbscan_keep_small,
          "true: an instance with fewer points than `dbscan_min_points` is one cluster (DBSCAN "
          "calls every point noise), split at its class's diagonal and judged by the size and "
          "depth-gap filters; false: removed");
    visit("ground_filter", c.ground_filter,
          "instance points within `ground_clearance_m` of the ground model lose the instance "
          "label before DBSCAN");
    visit("ground_clearance_m", c.ground_clearance_m,
          "the ground model's tolerance (a kerb, 0.15 m) plus LiDAR range noise, rounded up");
    visit("ground_cell_m", c.ground.cell_m,
          "the ground model's cell side (`ground::GroundConfig`)");
    visit("ground_max_slope", c.ground.max_slope, "its steepest grade, rise over run");
    visit("ground_inlier_tol_m", c.ground.inlier_tol_m,
          "how far above its envelope a cell still counts as ground");
    visit("size_filter", c.size_filter,
          "after DBSCAN, a cluster whose depth would make its object larger than any of its "
          "class loses the label (see \"Depth-size consistency\")");
    visit("size_margin", c.size_margin,
          "how far past the class's physical limit a cluster's implied size may go (>= 1)");
    visit("depth_gap_filter", c.depth_gap_filter,
          "after the size filter, a cluster more than its class's largest footprint diagonal "
          "behind the instance's largest cluster loses the label (see \"Depth-gap "
          "consistency\")");
    visit("ground_exclude_instances", c.ground_exclude_instances,
          "the ground filter's model is built from the points outside every instance (false: "
          "from all points)");
    visit("split_wide_clusters", c.split_wide_clusters,
          "where the DBSCAN radius exceeds the class's footprint diagonal (a sparse instance), "
          "clusters are split at that diagonal before the size and depth-gap filters (see "
          "\"Session 8\")");
}

constexpr auto kKeys = [](LiftConfig& c, auto&& visit) { for_each_key(c, visit); };

// The ranges the table's types do not say; an error names "lift.KEY".
void check_ranges(const LiftConfig& c) {
    auto require = [](bool ok, const char* key, const char* what) {
        if (!ok) throw io::InputError("config", std::string("lift.") + key + ": " + what);
    };
    require(c.parallax.kernel_px > 0, "kernel_px", "must be positive");
    require(c.parallax.step_h_px > 0, "step_h_px", "must be positive");
    require(c.parallax.step_v_px > 0, "step_v_px", "must be positive");
    require(c.parallax.depth_ratio > 0.0, "depth_ratio", "must be positive");
    require(c.dbscan.eps_m > 0.0, "dbscan_eps_m", "must be positive");
    require(c.dbscan.min_points > 0, "dbscan_min_points", "must be positive");
    require(c.dbscan_eps_per_m >= 0.0, "dbscan_eps_per_m", "must be zero or positive");
    require(c.dbscan_eps_spacing >= 0.0, "dbscan_eps_spacing", "must be zero or positive");
    require(c.dbscan_eps_quantile >= 0.0 && c.dbscan_eps_quantile <= 1.0, "dbscan_eps_quantile",
            "must lie in [0, 1]");
    require(c.ground_clearance_m >= 0.0, "ground_clearance_m", "must be zero or positive");
    require(c.ground.cell_m > 0.0, "ground_cell_m", "must be positive");
    require(c.ground.max_slope >= 0.0, "ground_max_slope", "must be zero or positive");
    require(c.ground.inlier_tol_m >= 0.0, "ground_inlier_tol_m", "must be zero or positive");
    require(c.size_margin >= 1.0, "size_margin", "must be at least 1 (the class's limit)");
}

}  // namespace

nlohmann::json lift_config_to_json(const LiftConfig& config) {
    return config_to_json(config, kKeys);
}

nlohmann::json lift_default_config() {
    return lift_config_to_json(LiftConfig{});
}

lift::LiftConfig lift_config_from_json(const nlohmann::json& section) {
    const LiftConfig config = config_from_json<LiftConfig>(section, "lift", kKeys);
    check_ranges(config);
    return config;
}

std::string lift_config_table() {
    return config_markdown_table<LiftConfig>(kKeys);
}

}  // namespace zopp::pipeline
