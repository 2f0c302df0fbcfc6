// SPDX-License-Identifier: MIT
#include "zopp/commands/report_charts.hpp"

#include <cmath>

#include <fmt/core.h>

#include "zopp/core/taxonomy.hpp"
#include "zopp/render/palette.hpp"
#include "zopp/render/svg_chart.hpp"

namespace zopp::commands {

using pipeline::RunRecord;
namespace {

using Json = nlohmann::json;

// A detection group's colour: that of its class, or of its first member for the merged groups.
render::Rgb group_color(const std::string& group, std::size_t index) {
    const std::string name = group == "vehicle" ? "car" : group == "cyclist" ? "bicyclist" : group;
    if (const auto id = core::class_from_name(name)) return render::class_color(*id);
    return render::instance_color(static_cast<std::uint32_t>(index + 1));
}

std::vector<double> numbers(const Json& list) {
    std::vector<double> out;
    for (const Json& v : list)
        out.push_back(v.is_number() ? v.get<double>() : NAN);
    return out;
}

std::string pr_chart(const Json& det, const std::string& title) {
    render::LineChart chart{
        title, "recall", "precision", {}, std::array{0.0, 1.0}, std::array{0.0, 1.05}};
    std::size_t index = 0;
    for (const auto& [group, m] : det.items()) {
        if (m.contains("pr") && m["pr"]["l2"].is_object()) {
            chart.series.push_back({group, group_color(group, index),
                                    numbers(m["pr"]["l2"]["recall"]),
                                    numbers(m["pr"]["l2"]["precision"])});
        }
        ++index;
    }
    return chart.series.empty() ? "" : render::svg_line_chart(chart);
}

std::string range_chart(const Json& det, const std::string& title) {
    render::BarChart chart{title, "L2 AP", {}, {}, {"0-30 m", "30-50 m", "50+ m"}, {}, 1.0};
    const char* shards[3] = {"0-30", "30-50", "50+"};
    chart.values.resize(3);
    std::size_t index = 0;
    for (const auto& [group, m] : det.items()) {
        if (!m.contains("range")) continue;
        chart.series_names.push_back(group);
        chart.series_colors.push_back(group_color(group, index++));
        for (std::size_t s = 0; s < 3; ++s) {
            const Json& ap = m["range"][shards[s]]["l2"]["ap"];
            chart.values[s].push_back(ap.is_number() ? std::optional(ap.get<double>())
                                                     : std::nullopt);
        }
    }
    return chart.series_names.empty() ? "" : render::svg_bar_chart(chart);
}

std::string error_charts(const std::string& group, const Json& errors, render::Rgb color) {
    std::string html;
    const std::pair<const char*, const char*> quantities[] = {
        {"center_m", "BEV centre error (m)"},
        {"length_m", "length error, pred - truth (m)"},
        {"width_m", "width error, pred - truth (m)"},
        {"height_m", "height error, pred - truth (m)"},
        {"yaw_deg", "heading error (deg)"}};
    for (const auto& [key, label] : quantities) {
        if (!errors.contains(key)) continue;
        const Json& q = errors[key];
        const Json& h = q["histogram"];
        render::HistogramChart chart;
        chart.title = group + ": " + label;
        chart.x_label = q["median"].is_number()
                            ? fmt::format("median {:.3g}, {} matched boxes",
                                          q["median"].get<double>(), errors["matched"].dump())
                            : std::string("no matched boxes");
        chart.start = h["start"].get<double>();
        chart.width = h["width"].get<double>();
        chart.counts = h["counts"].get<std::vector<std::size_t>>();
        chart.below = h["below"].get<std::size_t>();
        chart.above = h["above"].get<std::size_t>();
        chart.color = color;
        html += render::svg_histogram(chart);
    }
    return html;
}

}  // namespace

std::string metrics_charts_html(const Json& metrics) {
    std::string html;
    for (const char* key : {"det", "det_camera"}) {
        if (!metrics.contains(key) || !metrics[key].is_object() || metrics[key].empty()) continue;
        const std::string where = std::string(key) == "det" ? "" : " (cameras' view)";
        const std::string charts = pr_chart(metrics[key], "precision / recall, L2" + where) +
                                   range_chart(metrics[key], "AP per range" + where);
        if (!charts.empty()) html += "<div class=\"charts\">" + charts + "</div>";
    }
    if (metrics.contains("det")) {
        std::size_t index = 0;
        for (const auto& [group, m] : metrics["det"].items()) {
            // Groups whose detections found no object have nothing to draw.
            if (m.contains("errors") && m["errors"].value("matched", 0) > 0)
                html += "<div class=\"charts\">" +
                        error_charts(group, m["errors"], group_color(group, index)) + "</div>";
            ++index;
        }
    }
    return html;
}

std::string timing_charts_html(const RunRecord& record,
                               const std::vector<std::string>& stage_order) {
    render::LineChart chart{"seconds per frame, per stage", "frame", "seconds", {}, {}, {}};
    std::size_t index = 0;
    for (const std::string& name : stage_order) {
        const auto found = record.stages.find(name);
        ++index;
        if (found == record.stages.end() || found->second.frame_seconds.empty()) continue;
        render::ChartSeries series{name,
                                   render::instance_color(static_cast<std::uint32_t>(index)),
                                   {},
                                   found->second.frame_seconds};
        for (std::size_t f = 0; f < series.y.size(); ++f)
            series.x.push_back(static_cast<double>(f));
        chart.series.push_back(std::move(series));
    }
    if (chart.series.empty()) return "";
    return "<div class=\"charts\">" + render::svg_line_chart(chart) + "</div>";
}

}  // namespace zopp::commands
