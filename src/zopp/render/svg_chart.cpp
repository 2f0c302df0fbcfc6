// SPDX-License-Identifier: MIT
#include "zopp/render/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace zopp::render {
namespace {

// Every chart has the same frame: 380 x 230 px, the plot area inset for the axes and legend.
constexpr double kWidth = 380, kHeight = 230;
constexpr double kLeft = 48, kRight = 12, kTop = 26, kBottom = 40;

std::string num(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.4g", v);
    return text;
}

std::string color(const Rgb& c) {
    char text[16];
    std::snprintf(text, sizeof(text), "#%02x%02x%02x", c[0], c[1], c[2]);
    return text;
}

struct Frame {
    double x0, x1, y0, y1;  // data ranges
    [[nodiscard]] double px(double x) const {
        return kLeft + (x - x0) / (x1 - x0) * (kWidth - kLeft - kRight);
    }
    [[nodiscard]] double py(double y) const {
        return kHeight - kBottom - (y - y0) / (y1 - y0) * (kHeight - kTop - kBottom);
    }
};

std::string text(
    double x, double y, std::string_view s, const char* anchor = "start", const char* extra = "") {
    return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" text-anchor=\"" + anchor + "\"" +
           extra + ">" + xml_escape(s) + "</text>";
}

std::string open_svg(std::string_view title) {
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" width=\"" + num(kWidth) +
           "\" height=\"" + num(kHeight) + "\" viewBox=\"0 0 " + num(kWidth) + " " + num(kHeight) +
           "\" font-family=\"sans-serif\" font-size=\"10\" fill=\"#ccc\">"
           "<rect width=\"100%\" height=\"100%\" fill=\"#1b1b1b\"/>" +
           text(kWidth / 2, 15, title, "middle", " font-size=\"12\" font-weight=\"bold\"");
}

// Axes, ticks and their labels; x_ticks may be empty (bar charts label their groups).
std::string axes(const Frame& f,
                 const std::vector<double>& x_ticks,
                 std::string_view x_label,
                 std::string_view y_label) {
    std::string s;
    for (const double t : nice_ticks(f.y0, f.y1, 5)) {
        s += "<line x1=\"" + num(kLeft) + "\" x2=\"" + num(kWidth - kRight) + "\" y1=\"" +
             num(f.py(t)) + "\" y2=\"" + num(f.py(t)) + "\" stroke=\"#333\"/>";
        s += text(kLeft - 4, f.py(t) + 3, num(t), "end");
    }
    for (const double t : x_ticks) {
        s += "<line x1=\"" + num(f.px(t)) + "\" x2=\"" + num(f.px(t)) + "\" y1=\"" +
             num(kHeight - kBottom) + "\" y2=\"" + num(kHeight - kBottom + 4) +
             "\" stroke=\"#888\"/>";
        s += text(f.px(t), kHeight - kBottom + 14, num(t), "middle");
    }
    s += "<rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" +
         num(kWidth - kLeft - kRight) + "\" height=\"" + num(kHeight - kTop - kBottom) +
         "\" fill=\"none\" stroke=\"#666\"/>";
    s += text((kLeft + kWidth - kRight) / 2, kHeight - 6, x_label, "middle");
    s +=
        text(12, (kTop + kHeight - kBottom) / 2, y_label, "middle",
             (" transform=\"rotate(-90 12 " + num((kTop + kHeight - kBottom) / 2) + ")\"").c_str());
    return s;
}

std::string legend(const std::vector<std::pair<std::string, Rgb>>& entries) {
    std::string s;
    double y = kTop + 10;
    for (const auto& [name, c] : entries) {
        s += "<rect x=\"" + num(kWidth - kRight - 96) + "\" y=\"" + num(y - 7) +
             "\" width=\"8\" height=\"8\" fill=\"" + color(c) + "\"/>";
        s += text(kWidth - kRight - 84, y, name);
        y += 12;
    }
    return s;
}

}  // namespace

std::string xml_escape(std::string_view text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::vector<double> nice_ticks(double low, double high, int count) {
    std::vector<double> ticks;
    if (!(high > low) || count < 1) return {low};
    const double raw = (high - low) / count;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    double step = power;
    for (const double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * power;
        if (step >= raw) break;
    }
    for (double t = std::ceil(low / step - 1e-9) * step; t <= high + 1e-9 * step; t += step)
        ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    return ticks;
}

std::string svg_line_chart(const LineChart& chart) {
    double x0 = INFINITY, x1 = -INFINITY, y1 = 0.0;
    for (const ChartSeries& s : chart.series) {
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
            x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y1 = std::max(y1, s.y[i]);
        }
    }
    if (chart.x_range) x0 = (*chart.x_range)[0], x1 = (*chart.x_range)[1];
    if (!(x1 > x0)) x0 = 0.0, x1 = 1.0;
    Frame f{x0, x1, 0.0, y1 > 0.0 ? y1 * 1.05 : 1.0};
    if (chart.y_range) f.y0 = (*chart.y_range)[0], f.y1 = (*chart.y_range)[1];
    std::string svg =
        open_svg(chart.title) + axes(f, nice_ticks(f.x0, f.x1, 5), chart.x_label, chart.y_label);
    std::vector<std::pair<std::string, Rgb>> entries;
    for (const ChartSeries& s : chart.series) {
        std::string points;
        auto flush = [&] {
            if (!points.empty())
                svg += "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\"" + color(s.color) +
                       "\" points=\"" + points + "\"/>";
            points.clear();
        };
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
                flush();
                continue;
            }
            points += num(f.px(s.x[i])) + "," + num(f.py(s.y[i])) + " ";
        }
        flush();
        entries.emplace_back(s.name, s.color);
    }
    return svg + legend(entries) + "</svg>";
}

std::string svg_bar_chart(const BarChart& chart) {
    const Frame f{0.0, static_cast<double>(std::max<std::size_t>(1, chart.group_names.size())), 0.0,
                  chart.y_max};
    std::string svg = open_svg(chart.title) + axes(f, {}, "", chart.y_label);
    const std::size_t ns = std::max<std::size_t>(1, chart.series_names.size());
    const double slot = (f.px(1.0) - f.px(0.0)) * 0.8 / static_cast<double>(ns);
    for (std::size_t g = 0; g < chart.group_names.size(); ++g) {
        const double left = f.px(static_cast<double>(g)) + (f.px(1.0) - f.px(0.0)) * 0.1;
        for (std::size_t s = 0; s < ns && g < chart.values.size() && s < chart.values[g].size();
             ++s) {
            const double x = left + slot * static_cast<double>(s);
            const std::optional<double> v = chart.values[g][s];
            if (!v) {
                svg += text(x + slot / 2, f.py(0.0) - 3, "n/a", "middle", " font-size=\"8\"");
                continue;
            }
            const double top = f.py(std::clamp(*v, 0.0, chart.y_max));
            const Rgb c =
                s < chart.series_colors.size() ? chart.series_colors[s] : Rgb{150, 150, 150};
            svg += "<rect x=\"" + num(x) + "\" y=\"" + num(top) + "\" width=\"" + num(slot * 0.9) +
                   "\" height=\"" + num(f.py(0.0) - top) + "\" fill=\"" + color(c) + "\"><title>" +
                   xml_escape(chart.group_names[g] + " " +
                              (s < chart.series_names.size() ? chart.series_names[s] : "") + ": " +
                              num(*v)) +
                   "</title></rect>";
        }
        svg += text(f.px(static_cast<double>(g) + 0.5), kHeight - kBottom + 14,
                    chart.group_names[g], "middle");
    }
    std::vector<std::pair<std::string, Rgb>> entries;
    for (std::size_t s = 0; s < chart.series_names.size(); ++s)
        entries.emplace_back(chart.series_names[s], s < chart.series_colors.size()
                                                        ? chart.series_colors[s]
                                                        : Rgb{150, 150, 150});
    return svg + legend(entries) + "</svg>";
}

std::string svg_histogram(const HistogramChart& chart) {
    const std::size_t peak =
        chart.counts.empty() ? 0 : *std::max_element(chart.counts.begin(), chart.counts.end());
    const double end = chart.start + chart.width * static_cast<double>(chart.counts.size());
    const Frame f{chart.start, end > chart.start ? end : chart.start + 1.0, 0.0,
                  peak > 0 ? static_cast<double>(peak) * 1.1 : 1.0};
    std::string svg =
        open_svg(chart.title) + axes(f, nice_ticks(f.x0, f.x1, 5), chart.x_label, "boxes");
    for (std::size_t i = 0; i < chart.counts.size(); ++i) {
        if (chart.counts[i] == 0) continue;
        const double a = chart.start + chart.width * static_cast<double>(i);
        const double top = f.py(static_cast<double>(chart.counts[i]));
        svg += "<rect x=\"" + num(f.px(a)) + "\" y=\"" + num(top) + "\" width=\"" +
               num(std::max(1.0, f.px(a + chart.width) - f.px(a) - 1.0)) + "\" height=\"" +
               num(f.py(0.0) - top) + "\" fill=\"" + color(chart.color) + "\"><title>" +
               xml_escape(num(a) + " to " + num(a + chart.width) + ": " +
                          std::to_string(chart.counts[i])) +
               "</title></rect>";
    }
    if (chart.below > 0 || chart.above > 0) {
        svg += text(
            kWidth - kRight, kTop + 10,
            "below: " + std::to_string(chart.below) + ", above: " + std::to_string(chart.above),
            "end");
    }
    return svg + "</svg>";
}

}  // namespace zopp::render
