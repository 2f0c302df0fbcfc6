// SPDX-License-Identifier: MIT
// The letterbox's AVX2 kernels (letterbox_avx2.cpp), chosen at run time where the CPU has AVX2;
// the build itself targets baseline x86-64. Per lane the same float operations in the same order
// as the SSE2 paths of letterbox.cpp, so the same bits (tests/vision/vision_prep_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

// x86-64 with GCC or Clang: the vertical pass and the byte conversion have AVX2 versions.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ZOPP_LETTERBOX_AVX2 1
#endif

namespace zopp::vision::detail {

#if defined(ZOPP_LETTERBOX_AVX2)
/// Whether the CPU has AVX2 and set_letterbox_avx2 allows it.
[[nodiscard]] bool has_avx2();
/// n bytes to n floats, eight a step (zero-extended to int32, converted): exact.
void rgb_row_to_float_avx2(const std::uint8_t* src, std::size_t n, float* row);
/// sums[i] = sum over the taps t in order of w[t] * rows[t][i]; n a multiple of 8.
void resample_column_avx2(const std::vector<const float*>& rows,
                          const float* w,
                          std::size_t n,
                          float* sums);
#endif

}  // namespace zopp::vision::detail
