// SPDX-License-Identifier: MIT
// The image transform every model contract of docs/vision.md shares (SAM's ResizeLongestSide
// and padding): the camera image is scaled so its longer side is S, placed at the top-left of
// an S x S input, the rest zero; values are RGB in [0, 1], planar (C, H, W). Coordinates map by
// one scale, x_input = x_camera * scale (pixel edges, so box corners map exactly).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "zopp/core/image.hpp"

namespace zopp::vision {

struct Letterbox {
    int size = 0;        ///< S
    double scale = 1.0;  ///< input pixels per camera pixel
    int width_px = 0;    ///< the image's width inside the input, round(W * scale)
    int height_px = 0;
};

[[nodiscard]] Letterbox make_letterbox(int camera_width_px, int camera_height_px, int size);

/// Precomputed resampling weights of one axis: an antialiased linear (triangle) filter whose
/// support widens with the shrink factor, as PIL's bilinear resize does (what SAM's and
/// Grounding DINO's own preprocessing use), so a 1600 px image shrunk to 256 does not alias.
struct ResampleAxis {
    std::vector<int> first;  ///< per output pixel, the first source pixel
    std::vector<int> count;  ///< per output pixel, the number of taps
    /// taps, max_taps per output pixel: the count[o] of non-zero weight, then zeros
    std::vector<float> weights;
    /// The same weights, each repeated 4 times: one vector register per tap, loaded instead of
    /// broadcast per tap in the horizontal pass (the broadcasts were a sixth of its work).
    std::vector<float> weights4;
    int max_taps = 0;
};
[[nodiscard]] ResampleAxis make_resample_axis(int source_px, int target_px);

/// The transform of one image, reusable across frames of a camera (the weights depend only on
/// the sizes).
struct ImageTransform {
    Letterbox box;
    ResampleAxis x;
    ResampleAxis y;
};
[[nodiscard]] ImageTransform make_image_transform(int camera_width_px,
                                                  int camera_height_px,
                                                  int size);

/// Writes the letterboxed image into out (3 x S x S floats, planar RGB in [0, 1]). rgb is
/// 3-channel RGB or 1-channel grey of the transform's camera size. scratch is reused. Each
/// value is the vertical pass (the taps in order over source rows), then the horizontal one,
/// then / 255 and the clamp, in float: the same bits as that plain two-pass loop
/// (tests/vision/vision_prep_test.cpp).
void fill_input(const core::Image8& rgb,
                const ImageTransform& transform,
                std::span<float> out,
                std::vector<float>& scratch);

/// Whether fill_input may use its AVX2 kernels (the vertical pass, the byte conversion), which
/// it does by default where the CPU has AVX2; they give the same bits as the baseline SSE2 ones.
/// Returns whether AVX2 is now in use. For tests and benchmarks that compare the two.
bool set_letterbox_avx2(bool allowed);

}  // namespace zopp::vision
