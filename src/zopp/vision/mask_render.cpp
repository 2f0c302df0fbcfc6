// SPDX-License-Identifier: MIT
#include "zopp/vision/mask_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// Pixels [x, end) of one camera row of a track: v = upper + row_frac * (lower - upper) (the
// bilinear sample, the row's two cells already interpolated across the columns), and the pixel
// taken where v beats the current owner's logit (or 0 where it has none). Four pixels a step
// with SSE2; the same float operations, so the same bits as the scalar loop.
void blend_row(const float* upper,
               const float* lower,
               float row_frac,
               std::uint16_t id,
               std::size_t count,
               std::uint16_t* owner,
               float* best) {
    std::size_t x = 0;
#if defined(__SSE2__)
    const __m128 frac = _mm_set1_ps(row_frac);
    const __m128i zero = _mm_setzero_si128();
    const __m128i ids = _mm_set1_epi16(static_cast<short>(id));
    for (; x + 4 <= count; x += 4) {
        const __m128 up = _mm_loadu_ps(upper + x);
        const __m128 v = _mm_add_ps(up, _mm_mul_ps(frac, _mm_sub_ps(_mm_loadu_ps(lower + x), up)));
        __m128i who;
        std::memcpy(&who, owner + x, 8);  // four ids in the low half
        const __m128i nobody = _mm_cmpeq_epi32(_mm_unpacklo_epi16(who, zero), zero);
        const __m128 held = _mm_loadu_ps(best + x);  // garbage where nobody owns: masked
        const __m128 bar = _mm_andnot_ps(_mm_castsi128_ps(nobody), held);
        const __m128 wins = _mm_cmpgt_ps(v, bar);
        if (!_mm_movemask_ps(wins)) continue;
        _mm_storeu_ps(best + x, _mm_or_ps(_mm_and_ps(wins, v), _mm_andnot_ps(wins, held)));
        const __m128i wins32 = _mm_castps_si128(wins);
        const __m128i wins16 = _mm_packs_epi32(wins32, wins32);
        const __m128i now = _mm_or_si128(_mm_and_si128(wins16, ids), _mm_andnot_si128(wins16, who));
        std::memcpy(owner + x, &now, 8);
    }
#endif
    for (; x < count; ++x) {
        const float v = upper[x] + row_frac * (lower[x] - upper[x]);
        if (v > (owner[x] ? best[x] : 0.0F)) {
            best[x] = v;
            owner[x] = id;
        }
    }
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
    // so it needs no clearing from one frame to the next. Past its n pixels, two rows of
    // scratch: a grid row pair interpolated across the camera columns.
    best.resize(n + 2 * width);
    float* upper = best.data() + n;
    float* lower = upper + width;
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
        if (x0 >= x1) continue;
        const auto begin = static_cast<std::size_t>(x0);
        const auto count = static_cast<std::size_t>(x1 - x0);
        Tap rows{-1, -1, 0.0F};  // the grid rows upper and lower hold
        for (int y = y0; y < y1; ++y) {
            const Tap r = tap((y + 0.5) * grid_per_px - 0.5, mask_size);
            if (r.lo != rows.lo || r.hi != rows.hi) {
                // The camera rows between two grid rows share these (a camera row per 0.13
                // cells at 1920 -> 256): interpolated across the columns once, not per row.
                const float* top = t.logits.data() + static_cast<std::size_t>(r.lo) * m;
                const float* bottom = t.logits.data() + static_cast<std::size_t>(r.hi) * m;
                for (std::size_t i = 0; i < count; ++i) {
                    const Tap& c = columns[begin + i];
                    const auto lo = static_cast<std::size_t>(c.lo);
                    const auto hi = static_cast<std::size_t>(c.hi);
                    upper[i] = top[lo] + c.frac * (top[hi] - top[lo]);
                    lower[i] = bottom[lo] + c.frac * (bottom[hi] - bottom[lo]);
                }
                rows = r;
            }
            const std::size_t row = static_cast<std::size_t>(y) * width + begin;
            blend_row(upper, lower, r.frac, t.id, count, out.pixels.data() + row,
                      best.data() + row);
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
            if (x + 8 <= mask_size) {  // eight empty cells at once (most of the grid)
                std::uint64_t word = 0;
                std::memcpy(&word, row + x, sizeof word);
                if (!word) {
                    x += 7;
                    continue;
                }
            }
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
