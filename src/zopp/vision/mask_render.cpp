// SPDX-License-Identifier: MIT
#include "zopp/vision/mask_render.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::vision {
namespace {

float bilinear(const std::vector<float>& grid, int m, double gx, double gy) {
    gx = std::clamp(gx, 0.0, m - 1.0);
    gy = std::clamp(gy, 0.0, m - 1.0);
    const int x0 = static_cast<int>(gx);
    const int y0 = static_cast<int>(gy);
    const int x1 = std::min(x0 + 1, m - 1);
    const int y1 = std::min(y0 + 1, m - 1);
    const auto fx = static_cast<float>(gx - x0);
    const auto fy = static_cast<float>(gy - y0);
    const auto at = [&](int x, int y) { return grid[static_cast<std::size_t>(y * m + x)]; };
    const float top = at(x0, y0) + fx * (at(x1, y0) - at(x0, y0));
    const float bottom = at(x0, y1) + fx * (at(x1, y1) - at(x0, y1));
    return top + fy * (bottom - top);
}

}  // namespace

void render_instances(const std::vector<TrackMask>& tracks,
                      int mask_size,
                      double grid_per_px,
                      core::Image16& out,
                      std::vector<float>& best) {
    const std::size_t n =
        static_cast<std::size_t>(out.width_px) * static_cast<std::size_t>(out.height_px);
    out.pixels.assign(n, 0);
    best.assign(n, 0.0F);
    for (const TrackMask& t : tracks) {
        // The box grown by one cell: the bilinear support of its edge cells.
        const int x0 = std::max(0, static_cast<int>(std::floor((t.box.x0 - 1) / grid_per_px)));
        const int y0 = std::max(0, static_cast<int>(std::floor((t.box.y0 - 1) / grid_per_px)));
        const int x1 =
            std::min(out.width_px, static_cast<int>(std::ceil((t.box.x1 + 1) / grid_per_px)));
        const int y1 =
            std::min(out.height_px, static_cast<int>(std::ceil((t.box.y1 + 1) / grid_per_px)));
        for (int y = y0; y < y1; ++y) {
            const double gy = (y + 0.5) * grid_per_px - 0.5;
            for (int x = x0; x < x1; ++x) {
                const float v = bilinear(t.logits, mask_size, (x + 0.5) * grid_per_px - 0.5, gy);
                const std::size_t p =
                    static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width_px) +
                    static_cast<std::size_t>(x);
                if (v > best[p]) {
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
    std::vector<double> sum(static_cast<std::size_t>(channels), 0.0);
    std::size_t cells = 0;
    const auto plane = static_cast<std::size_t>(height) * static_cast<std::size_t>(width);
    for (int y = 0; y < mask_size; ++y) {
        for (int x = 0; x < mask_size; ++x) {
            if (!mask[static_cast<std::size_t>(y * mask_size + x)]) continue;
            const auto ey = static_cast<std::size_t>(y * height / mask_size);
            const auto ex = static_cast<std::size_t>(x * width / mask_size);
            for (std::size_t c = 0; c < sum.size(); ++c)
                sum[c] += embedding[c * plane + ey * static_cast<std::size_t>(width) + ex];
            ++cells;
        }
    }
    if (!cells) return {};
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
