// SPDX-License-Identifier: MIT
// The report's pictures (report/index.html of zopp render and zopp demo): inline SVG charts of
// a metrics document and of a run's stage timings, beside the tables (docs/report.md).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/pipeline/run_record.hpp"

namespace zopp::commands {

/// For "det" and "det_camera": precision/recall curves per detection group (L2), AP per range
/// bucket, and for "det" the histograms of each group's box errors (centre, length, width,
/// height, yaw). Metrics without the chart data (older documents) give fewer charts; none at all
/// give "".
[[nodiscard]] std::string metrics_charts_html(const nlohmann::json& metrics);

/// Seconds per frame of each stage that recorded frame_seconds (stage_order first), one line
/// per stage; "" when no stage did.
[[nodiscard]] std::string timing_charts_html(const pipeline::RunRecord& record,
                                             const std::vector<std::string>& stage_order);

}  // namespace zopp::commands
