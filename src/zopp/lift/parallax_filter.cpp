// SPDX-License-Identifier: MIT
#include "zopp/lift/parallax_filter.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "zopp/lift/projection.hpp"

namespace zopp::lift {
namespace {

// The kernel positions (window indices along one axis) whose k pixels cover pixel p: windows
// start at multiples of the step, at 0 .. (size - 1), and cover [start, start + k).
struct WindowSpan {
    int first;
    int last;  // inclusive
};
WindowSpan windows_covering(int pixel, int kernel_px, int step_px) {
    const int lowest_start = pixel - kernel_px + 1;
    const int first = lowest_start <= 0 ? 0 : (lowest_start + step_px - 1) / step_px;
    return {first, pixel / step_px};
}

// The far test of the paper, the same expression wherever it is used: a point is far if its
// depth exceeds the window's minimum by more than theta times that minimum.
bool is_far(float depth_m, float depth_min_m, double theta) {
    return (static_cast<double>(depth_m) - depth_min_m) / depth_min_m > theta;
}

using Window = ParallaxWorkspace::Window;

// The windows that can hold a point of the mask: the points' bounding box in window indices,
// nu x nv windows from (wu_lo, wv_lo), row by row.
struct WindowBox {
    int wu_lo = std::numeric_limits<int>::max();
    int wu_hi = -1;
    int wv_lo = std::numeric_limits<int>::max();
    int wv_hi = -1;
    std::size_t nu = 0;
    std::size_t nv = 0;
};

// Each point's covering windows, found once for the three passes, and their bounding box.
WindowBox find_window_spans(std::span<const MaskPoint> points,
                            int width_px,
                            int height_px,
                            const ParallaxFilterConfig& config,
                            std::vector<ParallaxWorkspace::Span>& spans) {
    const int k = config.kernel_px;
    WindowBox box;
    spans.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const WindowSpan su =
            windows_covering(pixel_index(points[i].u_px, width_px), k, config.step_h_px);
        const WindowSpan sv_ =
            windows_covering(pixel_index(points[i].v_px, height_px), k, config.step_v_px);
        spans[i] = {su.first, su.last, sv_.first, sv_.last};
        box.wu_lo = std::min(box.wu_lo, su.first);
        box.wu_hi = std::max(box.wu_hi, su.last);
        box.wv_lo = std::min(box.wv_lo, sv_.first);
        box.wv_hi = std::max(box.wv_hi, sv_.last);
    }
    box.nu = static_cast<std::size_t>(box.wu_hi - box.wu_lo + 1);
    box.nv = static_cast<std::size_t>(box.wv_hi - box.wv_lo + 1);
    return box;
}

void reset_windows(const WindowBox& box, std::vector<Window>& windows) {
    windows.assign(
        box.nu * box.nv,
        {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), 0U,
         std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
         std::numeric_limits<float>::infinity(), false});
}

// Visits the windows covering point i, with each window's horizontal index.
template <typename Visit>
void for_each_window(const WindowBox& box,
                     const ParallaxWorkspace::Span& span,
                     std::vector<Window>& windows,
                     Visit&& visit) {
    for (int wv = span.v_first; wv <= span.v_last; ++wv) {
        Window* row = &windows[static_cast<std::size_t>(wv - box.wv_lo) * box.nu];
        for (int wu = span.u_first; wu <= span.u_last; ++wu)
            visit(row[wu - box.wu_lo], wu);
    }
}

// SampleDepthPixel: each window's depth range.
void sample_depth(std::span<const MaskPoint> points, const WindowBox& box, ParallaxWorkspace& ws) {
    for (std::size_t i = 0; i < points.size(); ++i) {
        const float depth_m = points[i].depth_m;
        for_each_window(box, ws.spans[i], ws.windows, [&](Window& w, int) {
            w.depth_min_m = std::min(w.depth_min_m, depth_m);
            w.depth_max_m = std::max(w.depth_max_m, depth_m);
        });
    }
}

// SplitDepthPixel: in windows with (max - min) / min > theta, the near points' extent.
void split_windows(std::span<const MaskPoint> points,
                   const WindowBox& box,
                   double theta,
                   ParallaxWorkspace& ws,
                   ParallaxFilterStats& stats) {
    for (Window& w : ws.windows) {
        w.split = w.depth_max_m > w.depth_min_m && is_far(w.depth_max_m, w.depth_min_m, theta);
        stats.windows_split += w.split ? 1 : 0;
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        const MaskPoint& p = points[i];
        for_each_window(box, ws.spans[i], ws.windows, [&](Window& w, int) {
            if (!w.split || is_far(p.depth_m, w.depth_min_m, theta)) return;
            ++w.near_count;
            w.near_u_min_px = std::min(w.near_u_min_px, p.u_px);
            w.near_u_max_px = std::max(w.near_u_max_px, p.u_px);
            w.near_v_min_px = std::min(w.near_v_min_px, p.v_px);
        });
    }
    for (const Window& w : ws.windows) {
        if (!w.split) continue;
        if (w.near_count > 1) {
            ++stats.rect_many_near;
        } else {
            ++stats.rect_single_near;
        }
    }
}

// LocalRectConstruct and FilterOut. The rectangle: left and right from the near points'
// horizontal extent (case 1) or from the single near point to the kernel's right edge, the
// pseudo right boundary (case 2); top at the highest near point, bottom at the kernel's
// bottom edge. Every point lies inside its window, so the bottom bound always holds.
void filter_out(std::span<const MaskPoint> points,
                const WindowBox& box,
                const ParallaxFilterConfig& config,
                ParallaxWorkspace& ws,
                std::span<std::uint8_t> removed,
                ParallaxFilterStats& stats) {
    const int k = config.kernel_px;
    const int sh = config.step_h_px;
    const double theta = config.depth_ratio;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const MaskPoint& p = points[i];
        bool remove = false;
        for_each_window(box, ws.spans[i], ws.windows, [&](Window& w, int wu) {
            if (remove || !w.split || !is_far(p.depth_m, w.depth_min_m, theta)) return;
            const float right_px =
                w.near_count > 1 ? w.near_u_max_px : static_cast<float>(wu * sh + k) - 0.5F;
            if (p.u_px >= w.near_u_min_px && p.u_px <= right_px && p.v_px >= w.near_v_min_px) {
                remove = true;
            }
        });
        if (remove) {
            if (removed[i] == 0) ++stats.points_removed;
            removed[i] = 1;
        }
    }
}

}  // namespace

ParallaxFilterStats filter_mask_parallax(std::span<const MaskPoint> points,
                                         int width_px,
                                         int height_px,
                                         const ParallaxFilterConfig& config,
                                         std::span<std::uint8_t> removed,
                                         ParallaxWorkspace& workspace) {
    if (config.kernel_px <= 0 || config.step_h_px <= 0 || config.step_v_px <= 0) {
        throw std::invalid_argument("parallax filter: kernel and steps must be positive");
    }
    ParallaxFilterStats stats;
    if (points.size() < 2) return stats;
    const WindowBox box = find_window_spans(points, width_px, height_px, config, workspace.spans);
    reset_windows(box, workspace.windows);
    sample_depth(points, box, workspace);
    split_windows(points, box, config.depth_ratio, workspace, stats);
    filter_out(points, box, config, workspace, removed, stats);
    return stats;
}

}  // namespace zopp::lift
