// SPDX-License-Identifier: MIT
#include "zopp/vision/letterbox.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
    axis.weights4.resize(axis.weights.size() * 4);
    for (std::size_t i = 0; i < axis.weights.size(); ++i)
        std::fill_n(axis.weights4.begin() + static_cast<std::ptrdiff_t>(i * 4), 4, axis.weights[i]);
    return axis;
}

ImageTransform make_image_transform(int camera_width_px, int camera_height_px, int size) {
    ImageTransform t;
    t.box = make_letterbox(camera_width_px, camera_height_px, size);
    t.x = make_resample_axis(camera_width_px, t.box.width_px);
    t.y = make_resample_axis(camera_height_px, t.box.height_px);
    return t;
}

namespace {

// Four floats in one SSE register (GCC / Clang vector extension, any target): each lane is the
// same IEEE single-precision operation as the scalar code it replaces, so the results are the
// same bits as a per-element loop (tests/vision/vision_prep_test.cpp checks it against one).
using Float4 = float __attribute__((vector_size(16)));
using Bytes16 = std::uint8_t __attribute__((vector_size(16)));
using Int16 = std::int32_t __attribute__((vector_size(64)));
using Float16 = float __attribute__((vector_size(64)));

Float4 load4(const float* p) {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
void store4(float* p, Float4 v) {
    std::memcpy(p, &v, sizeof v);
}
Float4 splat(float v) {
    return Float4{v, v, v, v};
}

// The source row as floats, 3 channels (grey repeated).
void row_to_float(const std::uint8_t* src, std::size_t width, std::size_t channels, float* row) {
    if (channels == 1) {
        for (std::size_t i = 0; i < width; ++i)
            row[i * 3] = row[i * 3 + 1] = row[i * 3 + 2] = static_cast<float>(src[i]);
        return;
    }
    const std::size_t n = width * 3;
    std::size_t i = 0;
#if defined(__SSE2__)
    // Bytes unpacked against zero to 16 then 32 bits, four int32 -> float conversions: GCC
    // scalarises the generic __builtin_convertvector below on SSE2 (4.4 instructions a byte in
    // callgrind against about 1 here). Exact either way: every byte is a float integer.
    const __m128i zero = _mm_setzero_si128();
    for (; i + 16 <= n; i += 16) {
        const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + i));
        const __m128i lo = _mm_unpacklo_epi8(bytes, zero);
        const __m128i hi = _mm_unpackhi_epi8(bytes, zero);
        _mm_storeu_ps(row + i, _mm_cvtepi32_ps(_mm_unpacklo_epi16(lo, zero)));
        _mm_storeu_ps(row + i + 4, _mm_cvtepi32_ps(_mm_unpackhi_epi16(lo, zero)));
        _mm_storeu_ps(row + i + 8, _mm_cvtepi32_ps(_mm_unpacklo_epi16(hi, zero)));
        _mm_storeu_ps(row + i + 12, _mm_cvtepi32_ps(_mm_unpackhi_epi16(hi, zero)));
    }
#else
    for (; i + 16 <= n; i += 16) {  // widened to int32 first, then converted
        Bytes16 bytes;
        std::memcpy(&bytes, src + i, sizeof bytes);
        const Float16 values =
            __builtin_convertvector(__builtin_convertvector(bytes, Int16), Float16);
        std::memcpy(row + i, &values, sizeof values);
    }
#endif
    for (; i < n; ++i)
        row[i] = static_cast<float>(src[i]);
}

// One row resampled horizontally: dst[o * 3 + c] = sum over the taps t (in order) of
// w[t] * row[first[o] + t][c], one output pixel's r, g, b in the lanes of one register (the
// fourth lane is scratch: dst and row have one float of padding). Every output runs max_taps
// taps: those past count[o] have weight 0 and add +0.0, which leaves the sum unchanged (the same
// float operations in the same order as a loop over count[o] taps); row is padded by max_taps
// pixels for them.
template <std::size_t Taps>  // Taps = 0: axis.max_taps, known at run time only
void resample_row_taps(const float* row, const ResampleAxis& axis, float* dst) {
    const std::size_t taps = Taps != 0 ? Taps : static_cast<std::size_t>(axis.max_taps);
    const std::size_t outputs = axis.first.size();
    for (std::size_t o = 0; o < outputs; ++o) {
        const float* p = row + static_cast<std::size_t>(axis.first[o]) * 3;
        const float* w4 = axis.weights4.data() + o * taps * 4;
        Float4 sum = splat(0.0F);
#pragma GCC unroll 8
        for (std::size_t t = 0; t < taps; ++t)
            sum += load4(w4 + t * 4) * load4(p + t * 3);
        store4(dst + o * 3, sum);
    }
}

// The common tap counts as constants, so that the compiler unrolls the tap loop (the loop
// itself was a fifth of the letterbox's instructions); the same operations in the same order.
void resample_row(const float* row, const ResampleAxis& axis, float* dst) {
    switch (axis.max_taps) {
        case 3:
            return resample_row_taps<3>(row, axis, dst);  // enlargements
        case 5:
            return resample_row_taps<5>(row, axis, dst);  // 1920 or 1600 -> 1024
        case 7:
            return resample_row_taps<7>(row, axis, dst);  // 1920 -> 800
        default:
            return resample_row_taps<0>(row, axis, dst);
    }
}

// One output row of the vertical pass into sums: the taps in order over whole rows (rows[t] is
// tap t's resampled source row), then divided by 255 (the clamp to [0, 1] is the caller's).
template <std::size_t Count>  // Count = 0: rows.size(), known at run time only
void resample_column_taps(const std::vector<const float*>& rows,
                          const float* w,
                          std::size_t line,
                          float* sums) {
    const std::size_t count = Count != 0 ? Count : rows.size();
    const float* const* r = rows.data();
    std::size_t i = 0;
    for (; i + 4 <= line; i += 4) {
        Float4 sum = splat(0.0F);
#pragma GCC unroll 8
        for (std::size_t t = 0; t < count; ++t)
            sum += splat(w[t]) * load4(r[t] + i);
        store4(sums + i, sum / splat(255.0F));
    }
    for (; i < line; ++i) {
        float sum = 0.0F;
        for (std::size_t t = 0; t < count; ++t)
            sum += w[t] * r[t][i];
        sums[i] = sum / 255.0F;
    }
}

void resample_column(const std::vector<const float*>& rows,
                     const float* w,
                     std::size_t line,
                     float* sums) {
    switch (rows.size()) {
        case 3:
            return resample_column_taps<3>(rows, w, line, sums);
        case 4:
            return resample_column_taps<4>(rows, w, line, sums);
        case 5:
            return resample_column_taps<5>(rows, w, line, sums);
        default:
            return resample_column_taps<0>(rows, w, line, sums);
    }
}

}  // namespace

void fill_input(const core::Image8& rgb,
                const ImageTransform& transform,
                std::span<float> out,
                std::vector<float>& scratch) {
    const auto s = static_cast<std::size_t>(transform.box.size);
    const auto out_w = static_cast<std::size_t>(transform.box.width_px);
    const auto out_h = static_cast<std::size_t>(transform.box.height_px);
    const auto channels = static_cast<std::size_t>(rgb.channels);
    const auto in_w = static_cast<std::size_t>(rgb.width_px);
    const auto plane = s * s;
    const auto taps = static_cast<std::size_t>(transform.x.max_taps);
    // Scratch: the padded float source row, a ring of the last ring_rows horizontally resampled
    // rows (each source row is resampled once, when the first output row needs it, and the ring
    // stays in cache instead of a whole-image intermediate), and one output row.
    const auto ring_rows = static_cast<std::size_t>(transform.y.max_taps);
    const std::size_t row_floats = (in_w + taps) * 3 + 1;
    const std::size_t line = out_w * 3;
    const std::size_t stride = line + 1;
    scratch.resize(row_floats + ring_rows * stride + stride);
    float* row = scratch.data();
    float* ring = row + row_floats;
    float* sums = ring + ring_rows * stride;
    std::fill(row + in_w * 3, row + row_floats, 0.0F);  // the padding the zero-weight taps read
    std::size_t resampled = 0;                          // source rows resampled so far
    std::vector<const float*> taps_rows;                // an output row's source rows
    const auto ty = static_cast<std::size_t>(transform.y.max_taps);
    for (std::size_t o = 0; o < out_h; ++o) {
        const auto first = static_cast<std::size_t>(transform.y.first[o]);
        const auto count = static_cast<std::size_t>(transform.y.count[o]);
        for (; resampled < first + count; ++resampled) {
            row_to_float(rgb.pixels.data() + resampled * in_w * channels, in_w, channels, row);
            resample_row(row, transform.x, ring + (resampled % ring_rows) * stride);
        }
        taps_rows.clear();
        for (std::size_t t = 0; t < count; ++t)
            taps_rows.push_back(ring + ((first + t) % ring_rows) * stride);
        resample_column(taps_rows, transform.y.weights.data() + o * ty, line, sums);
        // Into the planar output, clamped to [0, 1]; the padding columns zero.
        for (std::size_t c = 0; c < 3; ++c) {
            float* dst = out.data() + c * plane + o * s;
            for (std::size_t x = 0; x < out_w; ++x)
                dst[x] = std::clamp(sums[x * 3 + c], 0.0F, 1.0F);
            std::fill(dst + out_w, dst + s, 0.0F);
        }
    }
    for (std::size_t c = 0; c < 3; ++c)  // the padding rows
        std::fill(out.begin() + static_cast<std::ptrdiff_t>(c * plane + out_h * s),
                  out.begin() + static_cast<std::ptrdiff_t>((c + 1) * plane), 0.0F);
}

}  // namespace zopp::vision
