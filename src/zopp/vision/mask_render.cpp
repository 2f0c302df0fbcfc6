// SPDX-License-Identifier: MIT
#include "zopp/vision/mask_render.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::vision {
namespace {

// Where camera pixel x (or a row y) samples the mask grid bilinearly: the two cells and the
// fraction between them, computed once per column and once per row instead of once per pixel
// (the same double arithmetic, so the same floats as a per-pixel evaluation).
struct Tap {
    int lo = 0;
    int hi = 0;
    float frac = 0.0F;
};

Tap tap(double g, int m) {
    g = std::clamp(g, 0.0, m - 1.0);
    Tap t;
    t.lo = static_cast<int>(g);
    t.hi = std::min(t.lo + 1, m - 1);
    t.frac = static_cast<float>(g - t.lo);
    return t;
}

}  // namespace

void render_instances(const std::vector<TrackMask>& tracks,
                      int mask_size,
                      double grid_per_px,
                      core::Image16& out,
                      std::vector<float>& best) {
    const auto width = static_cast<std::size_t>(out.width_px);
    const std::size_t n = width * static_cast<std::size_t>(out.height_px);
    out.pixels.assign(n, 0);
    // best[p] is the owner's logit, read only where out has an owner (elsewhere the bar is 0),
    // so it needs no clearing from one frame to the next.
    best.resize(n);
    std::vector<Tap> columns(width);
    for (std::size_t x = 0; x < width; ++x)
        columns[x] = tap((static_cast<double>(x) + 0.5) * grid_per_px - 0.5, mask_size);
    const auto m = static_cast<std::size_t>(mask_size);
    for (const TrackMask& t : tracks) {
        // The box grown by one cell: the bilinear support of its edge cells.
        const int x0 = std::max(0, static_cast<int>(std::floor((t.box.x0 - 1) / grid_per_px)));
        const int y0 = std::max(0, static_cast<int>(std::floor((t.box.y0 - 1) / grid_per_px)));
        const int x1 =
            std::min(out.width_px, static_cast<int>(std::ceil((t.box.x1 + 1) / grid_per_px)));
        const int y1 =
            std::min(out.height_px, static_cast<int>(std::ceil((t.box.y1 + 1) / grid_per_px)));
        for (int y = y0; y < y1; ++y) {
            const Tap r = tap((y + 0.5) * grid_per_px - 0.5, mask_size);
            const float* top = t.logits.data() + static_cast<std::size_t>(r.lo) * m;
            const float* bottom = t.logits.data() + static_cast<std::size_t>(r.hi) * m;
            const std::size_t row = static_cast<std::size_t>(y) * width;
            for (auto x = static_cast<std::size_t>(x0); x < static_cast<std::size_t>(x1); ++x) {
                const Tap& c = columns[x];
                const auto lo = static_cast<std::size_t>(c.lo);
                const auto hi = static_cast<std::size_t>(c.hi);
                const float upper = top[lo] + c.frac * (top[hi] - top[lo]);
                const float lower = bottom[lo] + c.frac * (bottom[hi] - bottom[lo]);
                const float v = upper + r.frac * (lower - upper);
                const std::size_t p = row + x;
                if (v > (out.pixels[p] ? best[p] : 0.0F)) {
                    best[p] = v;
                    out.pixels[p] = t.id;
                }
            }
        }
    }
}

std::vector<float> pooled_feature(std::span<const float> embedding,
                                  int channels,
                                  int height,
                                  int width,
                                  const std::vector<std::uint8_t>& mask,
                                  int mask_size) {
    // How many mask cells fall on each embedding cell, then per channel one pass over the
    // embedding cells hit: the channel planes are read contiguously and once, not once per mask
    // cell with a plane-sized stride (that gather was most of the tracker's step).
    const auto plane = static_cast<std::size_t>(height) * static_cast<std::size_t>(width);
    std::vector<std::uint32_t> hits(plane, 0);
    std::size_t cells = 0;
    for (int y = 0; y < mask_size; ++y) {
        const std::uint8_t* row = mask.data() + static_cast<std::size_t>(y * mask_size);
        const auto ey = static_cast<std::size_t>(y * height / mask_size);
        for (int x = 0; x < mask_size; ++x) {
            if (!row[x]) continue;
            ++hits[ey * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(x * width / mask_size)];
            ++cells;
        }
    }
    if (!cells) return {};
    std::vector<std::pair<std::size_t, double>> weighted;
    for (std::size_t e = 0; e < plane; ++e)
        if (hits[e]) weighted.emplace_back(e, static_cast<double>(hits[e]));
    std::vector<double> sum(static_cast<std::size_t>(channels), 0.0);
    for (std::size_t c = 0; c < sum.size(); ++c) {
        const float* channel = embedding.data() + c * plane;
        double s = 0.0;
        for (const auto& [e, n] : weighted)
            s += n * channel[e];
        sum[c] = s;
    }
    double norm = 0;
    for (const double v : sum)
        norm += v * v;
    norm = std::sqrt(norm);
    std::vector<float> feature(sum.size(), 0.0F);
    if (norm > 0)
        for (std::size_t c = 0; c < sum.size(); ++c)
            feature[c] = static_cast<float>(sum[c] / norm);
    return feature;
}

}  // namespace zopp::vision
