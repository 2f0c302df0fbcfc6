// SPDX-License-Identifier: MIT
#include "zopp/commands/metrics_curves.hpp"

#include <cmath>
#include <numbers>
#include <numeric>

#include "zopp/eval/box_errors.hpp"

namespace zopp::commands {
namespace {

using Json = nlohmann::json;

// v to a multiple of step (a power of ten below 1), as the shortest decimal (division by the
// exact integer 1 / step gives the double nearest that decimal).
double rounded(double v, double step) {
    const double per_unit = std::round(1.0 / step);
    return std::round(v * per_unit) / per_unit;
}

Json rounded_list(const std::vector<double>& values, double step) {
    Json list = Json::array();
    for (const double v : values)
        list.push_back(rounded(v, step));
    return list;
}

// Bins chosen so that a good labeller's errors spread over the middle: centre 0-2 m (the match
// distance) by 0.1 m, sizes -1..1 m by 0.1 m, yaw 0-180 degrees by 5.
struct Bins {
    double start;
    double width;
    std::size_t count;
};

Json quantity_json(const std::vector<double>& values, const Bins& bins, double step) {
    const eval::Histogram h = eval::histogram(values, bins.start, bins.width, bins.count);
    const double mean = values.empty() ? 0.0
                                       : std::accumulate(values.begin(), values.end(), 0.0) /
                                             static_cast<double>(values.size());
    return {{"mean", values.empty() ? Json(nullptr) : Json(rounded(mean, step))},
            {"median", values.empty() ? Json(nullptr) : Json(rounded(eval::median(values), step))},
            {"histogram",
             {{"start", h.start},
              {"width", h.width},
              {"counts", h.counts},
              {"below", h.below},
              {"above", h.above}}}};
}

}  // namespace

Json pr_curves_json(const eval::DetectionMetrics& metrics, const eval::DetectionConfig& config) {
    std::vector<double> cutoffs;
    for (int i = 0; i < config.num_score_cutoffs; ++i)
        cutoffs.push_back(config.num_score_cutoffs == 1
                              ? 0.0
                              : static_cast<double>(i) / (config.num_score_cutoffs - 1));
    Json pr = {{"cutoffs", rounded_list(cutoffs, 1e-4)}};
    const char* names[2] = {"l1", "l2"};
    for (std::size_t level = 0; level < 2; ++level) {
        const eval::LevelMetrics& m = metrics.level[level];
        pr[names[level]] = m.num_gt == 0
                               ? Json(nullptr)
                               : Json{{"precision", rounded_list(m.curve_precision, 1e-4)},
                                      {"recall", rounded_list(m.curve_recall, 1e-4)}};
    }
    return pr;
}

Json box_errors_json(const std::vector<eval::FrameBoxes>& frames) {
    const eval::BoxErrorConfig config;
    const std::vector<eval::BoxError> errors = eval::matched_box_errors(frames, config);
    std::vector<double> center, length, width, height, yaw;
    for (const eval::BoxError& e : errors) {
        center.push_back(e.center_m);
        length.push_back(e.length_m);
        width.push_back(e.width_m);
        height.push_back(e.height_m);
        yaw.push_back(e.yaw_rad * 180.0 / std::numbers::pi);
    }
    const Bins size_bins{-1.0, 0.1, 20};
    return {{"matched", errors.size()},
            {"match_distance_m", config.match_distance_m},
            {"center_m", quantity_json(center, {0.0, 0.1, 20}, 1e-4)},
            {"length_m", quantity_json(length, size_bins, 1e-4)},
            {"width_m", quantity_json(width, size_bins, 1e-4)},
            {"height_m", quantity_json(height, size_bins, 1e-4)},
            {"yaw_deg", quantity_json(yaw, {0.0, 5.0, 36}, 1e-3)}};
}

}  // namespace zopp::commands
