// SPDX-License-Identifier: MIT
// The detector and the segmenter of docs/vision.md, loaded through the runtime and checked
// against their contracts on load and on every call. Host-side code only: no libtorch here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "zopp/nn/contracts.hpp"
#include "zopp/nn/runtime.hpp"

namespace zopp::nn {

/// Loads path onto device ("cpu" | "cuda"). A CUDA request on a runtime without CUDA, a missing
/// file, a file libtorch cannot read: ModelError naming the file.
[[nodiscard]] std::unique_ptr<Module> load_module(Runtime& runtime,
                                                  const std::filesystem::path& path,
                                                  const std::string& device);

/// One image's raw detections, as the module returned them (padding included).
struct RawDetections {
    std::vector<float> boxes_xyxy;     ///< N x 4, input pixels of the S x S frame
    std::vector<float> scores;         ///< N, box confidence
    std::vector<float> label_scores;   ///< N, the label's (prompt's) own score
    std::vector<std::int64_t> labels;  ///< N, prompt index or -1
};

class DetectorModel {
  public:
    DetectorModel(Runtime& runtime, std::filesystem::path path, const std::string& device);
    [[nodiscard]] const DetectorSpec& spec() const { return spec_; }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    /// batch: [B, 3, S, S] RGB in [0, 1]. One RawDetections per image.
    [[nodiscard]] std::vector<RawDetections> detect(const HostTensor& batch) const;

  private:
    std::filesystem::path path_;
    std::string device_;
    std::unique_ptr<Module> module_;
    DetectorSpec spec_;
};

/// A segmenter's image embedding, kept where the module computed it, plus a host copy for the
/// appearance features (mask-pooled embeddings).
struct ImageEmbedding {
    ValuePtr value;                   ///< [1, C, h, w]
    std::vector<std::int64_t> shape;  ///< C, h, w
    std::vector<float> host;          ///< C x h x w
};

/// The decoder's answer for K boxes.
struct DecodedMasks {
    std::int64_t count = 0;
    std::vector<float> logits;  ///< K x M x M, > 0 inside
    std::vector<float> scores;  ///< K, predicted IoU
};

class SegmenterModel {
  public:
    SegmenterModel(Runtime& runtime, std::filesystem::path path, const std::string& device);
    [[nodiscard]] const SegmenterSpec& spec() const { return spec_; }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    /// batch: [B, 3, S, S] RGB in [0, 1]; one embedding per image.
    [[nodiscard]] std::vector<ImageEmbedding> encode(const HostTensor& batch) const;
    /// K boxes (xyxy, input pixels) with optional previous masks (K x M x M logits; has_mask
    /// 0 or 1 per box) -> K masks.
    [[nodiscard]] DecodedMasks decode(const ImageEmbedding& embedding,
                                      const std::vector<float>& boxes_xyxy,
                                      const std::vector<float>& mask_input,
                                      const std::vector<float>& has_mask) const;

  private:
    std::filesystem::path path_;
    std::string device_;
    std::unique_ptr<Module> module_;
    SegmenterSpec spec_;
};

}  // namespace zopp::nn
