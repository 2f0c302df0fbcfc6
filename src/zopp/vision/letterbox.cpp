// SPDX-License-Identifier: MIT
#include "zopp/vision/letterbox.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "zopp/vision/letterbox_avx2.hpp"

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
    const int window = static_cast<int>(std::ceil(support)) * 2 + 1;
    // Per output pixel, the taps of non-zero weight only: a source pixel whose centre lies on
    // the triangle's edge or outside it weighs 0, and dropping it leaves every sum the same
    // (it added +0.0); at 1920 -> 1024 that is 4 taps instead of the window's 5 (issue 18).
    std::vector<std::vector<double>> taps(static_cast<std::size_t>(target_px));
    axis.first.resize(static_cast<std::size_t>(target_px));
    axis.count.resize(static_cast<std::size_t>(target_px));
    for (int o = 0; o < target_px; ++o) {
        const double centre = (o + 0.5) / scale;  // in source pixel edges
        const int lo = std::max(0, static_cast<int>(std::floor(centre - support)));
        const int hi = std::min(source_px, static_cast<int>(std::ceil(centre + support)));
        const auto oi = static_cast<std::size_t>(o);
        std::vector<double>& w = taps[oi];
        int first = lo;
        for (int s = lo; s < hi && s < lo + window; ++s) {
            const double v = std::max(0.0, 1.0 - std::abs((s + 0.5 - centre) / support));
            if (v == 0.0 && w.empty()) {
                first = s + 1;  // a leading zero
                continue;
            }
            w.push_back(v);
        }
        while (w.size() > 1 && w.back() == 0.0)
            w.pop_back();
        if (w.empty()) {  // no pixel inside the triangle (cannot happen for a centre in range)
            first = std::clamp(static_cast<int>(centre), 0, source_px - 1);
            w.push_back(1.0);
        }
        axis.first[oi] = first;
        axis.count[oi] = static_cast<int>(w.size());
        axis.max_taps = std::max(axis.max_taps, axis.count[oi]);
    }
    const auto max_taps = static_cast<std::size_t>(axis.max_taps);
    axis.weights.assign(static_cast<std::size_t>(target_px) * max_taps, 0.0F);
    for (std::size_t o = 0; o < taps.size(); ++o) {
        double sum = 0.0;
        for (const double v : taps[o])
            sum += v;
        for (std::size_t t = 0; t < taps[o].size(); ++t)  // normalised as float, as before
            axis.weights[o * max_taps + t] =
                static_cast<float>(taps[o][t]) / static_cast<float>(sum);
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
// Each lane clamped to [0, 1] as std::clamp does, for the values it gets (sums of non-negative
// products: never NaN, never -0.0, where maxps and std::clamp would differ).
Float4 clamp01(Float4 v) {
#if defined(__SSE2__)
    return _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(1.0F));
#else
    const Float4 zero = splat(0.0F);
    const Float4 one = splat(1.0F);
    v = v < zero ? zero : v;
    return v > one ? one : v;
#endif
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

// One output row, resampled horizontally from the vertically resampled row: per output
// pixel o, sum over the taps t (in order) of w[t] * row[first[o] + t][c], one pixel's r, g, b in
// the lanes of one register (the fourth lane is scratch: row has one float of padding), then
// divided by 255 and clamped to [0, 1]. Every output runs max_taps taps: those past count[o]
// have weight 0 and add +0.0, which leaves the sum unchanged (the same float operations in the
// same order as a loop over count[o] taps); row is padded with zeros for them. The pixels go
// four at a time into the three planes (a 4 x 4 transpose of r, g, b, scratch), so that the
// planar write is four stores, not twelve scalar ones.
template <std::size_t Taps>  // Taps = 0: axis.max_taps, known at run time only
void resample_row_taps(const float* row, const ResampleAxis& axis, float* r, float* g, float* b) {
    const std::size_t taps = Taps != 0 ? Taps : static_cast<std::size_t>(axis.max_taps);
    const std::size_t outputs = axis.first.size();
    const auto pixel = [&](std::size_t o) {
        const float* p = row + static_cast<std::size_t>(axis.first[o]) * 3;
        const float* w4 = axis.weights4.data() + o * taps * 4;
        Float4 sum = splat(0.0F);
#pragma GCC unroll 8
        for (std::size_t t = 0; t < taps; ++t)
            sum += load4(w4 + t * 4) * load4(p + t * 3);
        return clamp01(sum / splat(255.0F));
    };
    std::size_t o = 0;
    for (; o + 4 <= outputs; o += 4) {
        const Float4 p0 = pixel(o);
        const Float4 p1 = pixel(o + 1);
        const Float4 p2 = pixel(o + 2);
        const Float4 p3 = pixel(o + 3);
        // Lanes: (r0 r1 r2 r3), (g0 ...), (b0 ...).
        const Float4 rg01 = __builtin_shufflevector(p0, p1, 0, 4, 1, 5);  // r0 r1 g0 g1
        const Float4 rg23 = __builtin_shufflevector(p2, p3, 0, 4, 1, 5);  // r2 r3 g2 g3
        const Float4 b01 = __builtin_shufflevector(p0, p1, 2, 6, 2, 6);   // b0 b1 . .
        const Float4 b23 = __builtin_shufflevector(p2, p3, 2, 6, 2, 6);   // b2 b3 . .
        store4(r + o, __builtin_shufflevector(rg01, rg23, 0, 1, 4, 5));
        store4(g + o, __builtin_shufflevector(rg01, rg23, 2, 3, 6, 7));
        store4(b + o, __builtin_shufflevector(b01, b23, 0, 1, 4, 5));
    }
    for (; o < outputs; ++o) {
        const Float4 v = pixel(o);
        r[o] = v[0];
        g[o] = v[1];
        b[o] = v[2];
    }
}

// The common tap counts as constants, so that the compiler unrolls the tap loop (the loop
// itself was a fifth of the letterbox's instructions); the same operations in the same order.
void resample_row(const float* row, const ResampleAxis& axis, float* r, float* g, float* b) {
    switch (axis.max_taps) {
        case 2:
            return resample_row_taps<2>(row, axis, r, g, b);  // enlargements
        case 3:
            return resample_row_taps<3>(row, axis, r, g, b);
        case 4:
            return resample_row_taps<4>(row, axis, r, g, b);  // 1920 or 1600 -> 1024
        case 5:
            return resample_row_taps<5>(row, axis, r, g, b);  // 1920 -> 800
        case 6:
            return resample_row_taps<6>(row, axis, r, g, b);
        case 7:
            return resample_row_taps<7>(row, axis, r, g, b);
        default:
            return resample_row_taps<0>(row, axis, r, g, b);
    }
}

// The vertical pass of one output row: sums[i] = the taps in order over whole source rows
// (rows[t] is tap t's source row as floats), four floats a step; n is a multiple of 4 (the
// rows are padded with zeros to a multiple of 8).
template <std::size_t Count>  // Count = 0: rows.size(), known at run time only
void resample_column_taps(const std::vector<const float*>& rows,
                          const float* w,
                          std::size_t n,
                          float* sums) {
    const std::size_t count = Count != 0 ? Count : rows.size();
    const float* const* r = rows.data();
    Float4 weight[Count != 0 ? Count : 1];
    if constexpr (Count != 0)
        for (std::size_t t = 0; t < Count; ++t)
            weight[t] = splat(w[t]);
    for (std::size_t i = 0; i < n; i += 4) {
        Float4 sum = splat(0.0F);
        if constexpr (Count != 0) {
#pragma GCC unroll 8
            for (std::size_t t = 0; t < Count; ++t)
                sum += weight[t] * load4(r[t] + i);
        } else {
            for (std::size_t t = 0; t < count; ++t)
                sum += splat(w[t]) * load4(r[t] + i);
        }
        store4(sums + i, sum);
    }
}

void resample_column(const std::vector<const float*>& rows,
                     const float* w,
                     std::size_t n,
                     float* sums) {
#if defined(ZOPP_LETTERBOX_AVX2)
    if (detail::has_avx2()) return detail::resample_column_avx2(rows, w, n, sums);
#endif
    switch (rows.size()) {
        case 1:
            return resample_column_taps<1>(rows, w, n, sums);
        case 2:
            return resample_column_taps<2>(rows, w, n, sums);
        case 3:
            return resample_column_taps<3>(rows, w, n, sums);
        case 4:
            return resample_column_taps<4>(rows, w, n, sums);
        case 5:
            return resample_column_taps<5>(rows, w, n, sums);
        case 6:
            return resample_column_taps<6>(rows, w, n, sums);
        case 7:
            return resample_column_taps<7>(rows, w, n, sums);
        default:
            return resample_column_taps<0>(rows, w, n, sums);
    }
}

// A source row as floats: the AVX2 conversion where the CPU has it (RGB), else row_to_float.
void convert_row(const std::uint8_t* src, std::size_t width, std::size_t channels, float* row) {
#if defined(ZOPP_LETTERBOX_AVX2)
    if (channels == 3 && detail::has_avx2())
        return detail::rgb_row_to_float_avx2(src, width * 3, row);
#endif
    row_to_float(src, width, channels, row);
}

}  // namespace

// One pass from the 8-bit rows to the planar input: each source row is converted to floats
// once, into a ring of the last max_taps rows; each output row is the vertical sum of its
// source rows (a row of the source's width), then resampled horizontally, scaled, clamped and
// written to the three planes. Vertical first: the horizontal pass, the costlier per value,
// then runs on the output's rows only (683 for 1280 source rows at 1920 -> 1024), and the
// vertical sum reads the ring while it is in cache (issue 18's per-image budget).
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
    // Scratch: a ring of the last ring_rows source rows as floats (RGB, padded with zeros to a
    // multiple of 8, the vertical pass's widest step), and the vertically resampled row, padded
    // with zeros past the image for the horizontal pass's zero-weight taps and its fourth lane.
    const auto ring_rows = static_cast<std::size_t>(transform.y.max_taps);
    const std::size_t n = (in_w * 3 + 7) / 8 * 8;
    const std::size_t row_floats = std::max(n, (in_w + taps) * 3 + 1);
    scratch.resize(ring_rows * n + row_floats);
    float* ring = scratch.data();
    float* mid = ring + ring_rows * n;
    for (std::size_t k = 0; k < ring_rows; ++k)
        std::fill(ring + k * n + in_w * 3, ring + (k + 1) * n, 0.0F);
    std::fill(mid + n, mid + row_floats, 0.0F);
    std::size_t converted = 0;            // source rows converted so far
    std::vector<const float*> taps_rows;  // an output row's source rows
    const auto ty = static_cast<std::size_t>(transform.y.max_taps);
    for (std::size_t o = 0; o < out_h; ++o) {
        const auto first = static_cast<std::size_t>(transform.y.first[o]);
        const auto count = static_cast<std::size_t>(transform.y.count[o]);
        for (; converted < first + count; ++converted)
            convert_row(rgb.pixels.data() + converted * in_w * channels, in_w, channels,
                        ring + (converted % ring_rows) * n);
        taps_rows.clear();
        for (std::size_t t = 0; t < count; ++t)
            taps_rows.push_back(ring + ((first + t) % ring_rows) * n);
        resample_column(taps_rows, transform.y.weights.data() + o * ty, n, mid);
        float* r = out.data() + o * s;
        resample_row(mid, transform.x, r, r + plane, r + 2 * plane);
        for (std::size_t c = 0; c < 3; ++c)  // the padding columns
            std::fill(r + c * plane + out_w, r + c * plane + s, 0.0F);
    }
    for (std::size_t c = 0; c < 3; ++c)  // the padding rows
        std::fill(out.begin() + static_cast<std::ptrdiff_t>(c * plane + out_h * s),
                  out.begin() + static_cast<std::ptrdiff_t>((c + 1) * plane), 0.0F);
}

}  // namespace zopp::vision
