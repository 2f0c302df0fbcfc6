// SPDX-License-Identifier: MIT
#include "zopp/render/svg_chart.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace zopp::render {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

TEST(SvgChart, NiceTicksAreRoundNumbersCoveringTheRange) {
    const std::vector<double> unit = nice_ticks(0.0, 1.0, 5);
    ASSERT_EQ(unit.size(), 6U);
    for (std::size_t i = 0; i < unit.size(); ++i)
        EXPECT_NEAR(unit[i], 0.2 * static_cast<double>(i), 1e-12);
    const std::vector<double> t = nice_ticks(0.0, 37.0, 4);
    EXPECT_EQ(t.front(), 0.0);
    EXPECT_DOUBLE_EQ(t[1], 10.0);
    EXPECT_LE(t.back(), 37.0);
}

TEST(SvgChart, DrawsOneShapePerSeriesBarAndBinAndEscapesLabels) {
    LineChart line{"PR <car>",          "recall", "precision", {}, std::array{0.0, 1.0},
                   std::array{0.0, 1.0}};
    line.series.push_back({"a&b", {255, 0, 0}, {0, 0.5, 1}, {1, 0.8, 0.2}});
    line.series.push_back({"gap", {0, 255, 0}, {0, 0.5, 1}, {1, NAN, 0.2}});  // broken in two
    const std::string svg = svg_line_chart(line);
    EXPECT_EQ(count(svg, "<polyline"), 3U);
    EXPECT_NE(svg.find("PR &lt;car&gt;"), std::string::npos);
    EXPECT_NE(svg.find("a&amp;b"), std::string::npos);
    EXPECT_EQ(svg.find("<car>"), std::string::npos);

    BarChart bars{"AP",
                  "AP",
                  {"vehicle", "pedestrian"},
                  {{1, 2, 3}, {4, 5, 6}},
                  {"near", "far"},
                  {{0.9, std::nullopt}, {0.5, 0.25}},
                  1.0};
    const std::string bar_svg = svg_bar_chart(bars);
    EXPECT_EQ(count(bar_svg, "<title>"), 3U);  // three defined values
    EXPECT_EQ(count(bar_svg, ">n/a<"), 1U);

    HistogramChart hist{"err", "m", 0.0, 0.5, {3, 0, 1}, 2, 0, {9, 9, 9}};
    const std::string hist_svg = svg_histogram(hist);
    EXPECT_EQ(count(hist_svg, "<title>"), 2U);  // empty bins draw nothing
    EXPECT_NE(hist_svg.find("below: 2"), std::string::npos);
}

}  // namespace
}  // namespace zopp::render
