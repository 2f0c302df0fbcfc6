// SPDX-License-Identifier: MIT
#include "zopp/vision/letterbox_avx2.hpp"

#include <atomic>
#include <cstring>

#include "zopp/vision/letterbox.hpp"

#if defined(ZOPP_LETTERBOX_AVX2)
#include <immintrin.h>
#endif

namespace zopp::vision {

#if defined(ZOPP_LETTERBOX_AVX2)
namespace detail {
namespace {
std::atomic<bool> avx2_allowed{true};  // set_letterbox_avx2

}  // namespace

bool has_avx2() {
    static const bool cpu = __builtin_cpu_supports("avx2");
    return cpu && avx2_allowed.load(std::memory_order_relaxed);
}

// row_to_float for RGB rows, eight bytes a step (zero-extended to int32, converted): exact, as
// the SSE2 version.
__attribute__((target("avx2"))) void rgb_row_to_float_avx2(const std::uint8_t* src,
                                                           std::size_t n,
                                                           float* row) {
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        __m128i bytes;
        std::memcpy(&bytes, src + i, 8);
        _mm256_storeu_ps(row + i, _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(bytes)));
    }
    for (; i < n; ++i)
        row[i] = static_cast<float>(src[i]);
}

// resample_column_taps with eight lanes: per lane the same operations in the same order, so
// the same bits. n is a multiple of 8 here (fill_input pads the rows to it).
template <std::size_t Count>
__attribute__((target("avx2"))) void resample_column_taps_avx2(
    const std::vector<const float*>& rows, const float* w, std::size_t n, float* sums) {
    const std::size_t count = Count != 0 ? Count : rows.size();
    const float* const* r = rows.data();
    for (std::size_t i = 0; i < n; i += 8) {
        __m256 sum = _mm256_setzero_ps();
#pragma GCC unroll 8
        for (std::size_t t = 0; t < count; ++t)
            sum =
                _mm256_add_ps(sum, _mm256_mul_ps(_mm256_set1_ps(w[t]), _mm256_loadu_ps(r[t] + i)));
        _mm256_storeu_ps(sums + i, sum);
    }
}

void resample_column_avx2(const std::vector<const float*>& rows,
                          const float* w,
                          std::size_t n,
                          float* sums) {
    switch (rows.size()) {
        case 1:
            return resample_column_taps_avx2<1>(rows, w, n, sums);
        case 2:
            return resample_column_taps_avx2<2>(rows, w, n, sums);
        case 3:
            return resample_column_taps_avx2<3>(rows, w, n, sums);
        case 4:
            return resample_column_taps_avx2<4>(rows, w, n, sums);
        case 5:
            return resample_column_taps_avx2<5>(rows, w, n, sums);
        case 6:
            return resample_column_taps_avx2<6>(rows, w, n, sums);
        default:
            return resample_column_taps_avx2<0>(rows, w, n, sums);
    }
}
}  // namespace detail
#endif

bool set_letterbox_avx2(bool allowed) {
#if defined(ZOPP_LETTERBOX_AVX2)
    detail::avx2_allowed.store(allowed, std::memory_order_relaxed);
    return detail::has_avx2();
#else
    (void)allowed;
    return false;
#endif
}

}  // namespace zopp::vision
