// SPDX-License-Identifier: MIT
// From the tracker's mask grid back to the camera: each track's logits are sampled bilinearly
// at the camera pixels of its box only (so the cost follows the objects' area, not the image's),
// and a pixel goes to the track of largest logit > 0 (the tracker's own ownership rule).
// Also the appearance feature of a mask: the encoder's embedding averaged over the mask.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "zopp/core/image.hpp"
#include "zopp/vision/mask_tracker.hpp"

namespace zopp::vision {

/// out (width x height) gets the tracks' ids; grid_per_px = mask cells per camera pixel.
/// best is scratch (resized here).
void render_instances(const std::vector<TrackMask>& tracks,
                      int mask_size,
                      double grid_per_px,
                      core::Image16& out,
                      std::vector<float>& best);

/// The unit-length mean of embedding's C-vectors (C x h x w, covering the grid's square) at the
/// cells of mask (M x M, 1 = inside); empty if the mask is empty.
[[nodiscard]] std::vector<float> pooled_feature(std::span<const float> embedding,
                                                int channels,
                                                int height,
                                                int width,
                                                const std::vector<std::uint8_t>& mask,
                                                int mask_size);

}  // namespace zopp::vision
