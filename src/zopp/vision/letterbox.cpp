// SPDX-License-Identifier: MIT
#include "zopp/vision/letterbox.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::vision {

Letterbox make_letterbox(int camera_width_px, int camera_height_px, int size) {
    Letterbox box;
    box.size = size;
    box.scale = static_cast<double>(size) / std::max(camera_width_px, camera_height_px);
    box.width_px = std::clamp(static_cast<int>(std::lround(camera_width_px * box.scale)), 1, size);
    box.height_px =
        std::clamp(static_cast<int>(std::lround(camera_height_px * box.scale)), 1, size);
    return box;
}

ResampleAxis make_resample_axis(int source_px, int target_px) {
    ResampleAxis axis;
    const double scale = static_cast<double>(target_px) / source_px;
    const double support = scale < 1.0 ? 1.0 / scale : 1.0;  // the triangle's half width
    axis.max_taps = static_cast<int>(std::ceil(support)) * 2 + 1;
    const auto taps = static_cast<std::size_t>(axis.max_taps);
    axis.first.resize(static_cast<std::size_t>(target_px));
    axis.count.resize(static_cast<std::size_t>(target_px));
    axis.weights.assign(static_cast<std::size_t>(target_px) * taps, 0.0F);
    for (int o = 0; o < target_px; ++o) {
        const double centre = (o + 0.5) / scale;  // in source pixel edges
        const int lo = std::max(0, static_cast<int>(std::floor(centre - support)));
        const int hi = std::min(source_px, static_cast<int>(std::ceil(centre + support)));
        const auto oi = static_cast<std::size_t>(o);
        double sum = 0.0;
        int n = 0;
        for (int s = lo; s < hi && n < axis.max_taps; ++s, ++n) {
            const double w = std::max(0.0, 1.0 - std::abs((s + 0.5 - centre) / support));
            axis.weights[oi * taps + static_cast<std::size_t>(n)] = static_cast<float>(w);
            sum += w;
        }
        for (int t = 0; t < n; ++t)
            axis.weights[oi * taps + static_cast<std::size_t>(t)] /= static_cast<float>(sum);
        axis.first[oi] = lo;
        axis.count[oi] = n;
    }
    return axis;
}

ImageTransform make_image_transform(int camera_width_px, int camera_height_px, int size) {
    ImageTransform t;
    t.box = make_letterbox(camera_width_px, camera_height_px, size);
    t.x = make_resample_axis(camera_width_px, t.box.width_px);
    t.y = make_resample_axis(camera_height_px, t.box.height_px);
    return t;
}

void fill_input(const core::Image8& rgb,
                const ImageTransform& transform,
                std::span<float> out,
                std::vector<float>& scratch) {
    const int s = transform.box.size;
    const int out_w = transform.box.width_px;
    const int out_h = transform.box.height_px;
    const auto channels = static_cast<std::size_t>(rgb.channels);
    const auto in_w = static_cast<std::size_t>(rgb.width_px);
    const auto plane = static_cast<std::size_t>(s) * static_cast<std::size_t>(s);
    std::fill(out.begin(), out.end(), 0.0F);
    // Horizontal pass: rows of the source, out_w columns, interleaved channels kept.
    scratch.resize(static_cast<std::size_t>(rgb.height_px) * static_cast<std::size_t>(out_w) * 3);
    const auto tx = static_cast<std::size_t>(transform.x.max_taps);
    for (std::size_t row = 0; row < static_cast<std::size_t>(rgb.height_px); ++row) {
        const std::uint8_t* src = rgb.pixels.data() + row * in_w * channels;
        float* dst = scratch.data() + row * static_cast<std::size_t>(out_w) * 3;
        for (std::size_t o = 0; o < static_cast<std::size_t>(out_w); ++o) {
            float acc[3] = {0.0F, 0.0F, 0.0F};
            const auto first = static_cast<std::size_t>(transform.x.first[o]);
            const float* w = transform.x.weights.data() + o * tx;
            for (std::size_t t = 0; t < static_cast<std::size_t>(transform.x.count[o]); ++t) {
                const std::uint8_t* p = src + (first + t) * channels;
                for (std::size_t c = 0; c < 3; ++c)
                    acc[c] += w[t] * p[channels == 1 ? 0 : c];
            }
            for (std::size_t c = 0; c < 3; ++c)
                dst[o * 3 + c] = acc[c];
        }
    }
    // Vertical pass into the planar output, scaled to [0, 1].
    const auto ty = static_cast<std::size_t>(transform.y.max_taps);
    for (std::size_t o = 0; o < static_cast<std::size_t>(out_h); ++o) {
        const auto first = static_cast<std::size_t>(transform.y.first[o]);
        const float* w = transform.y.weights.data() + o * ty;
        for (std::size_t x = 0; x < static_cast<std::size_t>(out_w); ++x) {
            float acc[3] = {0.0F, 0.0F, 0.0F};
            for (std::size_t t = 0; t < static_cast<std::size_t>(transform.y.count[o]); ++t) {
                const float* p =
                    scratch.data() + ((first + t) * static_cast<std::size_t>(out_w) + x) * 3;
                for (std::size_t c = 0; c < 3; ++c)
                    acc[c] += w[t] * p[c];
            }
            for (std::size_t c = 0; c < 3; ++c)
                out[c * plane + o * static_cast<std::size_t>(s) + x] =
                    std::clamp(acc[c] / 255.0F, 0.0F, 1.0F);
        }
    }
}

}  // namespace zopp::vision
