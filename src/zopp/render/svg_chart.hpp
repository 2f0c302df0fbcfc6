// SPDX-License-Identifier: MIT
// Small charts as inline SVG text, for the HTML report (no script, no network): line charts
// (precision/recall curves, per-frame timings), grouped bar charts (AP per range bucket) and
// histograms (box errors). Pure: numbers in, SVG text out; every label is XML-escaped.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zopp/render/palette.hpp"

namespace zopp::render {

struct ChartSeries {
    std::string name;
    Rgb color;
    std::vector<double> x;
    std::vector<double> y;  ///< same length as x; non-finite values break the line
};

struct LineChart {
    std::string title;
    std::string x_label;
    std::string y_label;
    std::vector<ChartSeries> series;
    std::optional<std::array<double, 2>> x_range;  ///< default: the data's
    std::optional<std::array<double, 2>> y_range;  ///< default: 0 to the data's maximum
};

struct BarChart {
    std::string title;
    std::string y_label;
    std::vector<std::string> series_names;  ///< one bar per series in each group
    std::vector<Rgb> series_colors;
    std::vector<std::string> group_names;
    /// [group][series]; empty optional: undefined (drawn as "n/a")
    std::vector<std::vector<std::optional<double>>> values;
    double y_max = 1.0;
};

struct HistogramChart {
    std::string title;
    std::string x_label;
    double start = 0.0;
    double width = 1.0;
    std::vector<std::size_t> counts;
    std::size_t below = 0;  ///< counted beside the axis, not drawn as bars
    std::size_t above = 0;
    Rgb color{120, 170, 255};
};

[[nodiscard]] std::string svg_line_chart(const LineChart& chart);
[[nodiscard]] std::string svg_bar_chart(const BarChart& chart);
[[nodiscard]] std::string svg_histogram(const HistogramChart& chart);

/// & < > " ' escaped, for SVG/HTML text and attribute values.
[[nodiscard]] std::string xml_escape(std::string_view text);

/// About count "nice" tick values (1, 2 or 5 times a power of ten) covering [low, high].
[[nodiscard]] std::vector<double> nice_ticks(double low, double high, int count);

}  // namespace zopp::render
