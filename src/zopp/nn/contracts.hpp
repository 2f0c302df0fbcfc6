// SPDX-License-Identifier: MIT
// The model contracts of docs/vision.md, checked on what a loaded module declares and returns.
// A mismatch is a ModelError naming the tensor and saying how it differs ("detector forward:
// output 'boxes' must be float32 [B=1, N, 4], got int64 [1, 900]").
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "zopp/nn/runtime.hpp"

namespace zopp::nn {

inline constexpr const char* kDetectorContract = "zopp-detector/1";
inline constexpr const char* kSegmenterContract = "zopp-segmenter/1";

/// A model file that cannot be used: its path and the problem, one line.
class ModelError : public std::runtime_error {
  public:
    ModelError(std::filesystem::path path, const std::string& problem)
        : std::runtime_error(path.string() + ": " + problem),
          path_(std::move(path)),
          problem_(problem) {}
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    [[nodiscard]] const std::string& problem() const { return problem_; }

  private:
    std::filesystem::path path_;
    std::string problem_;
};

/// A contract violation without the file (the model wrappers add it).
class ContractError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct DetectorSpec {
    std::int64_t input_size = 0;       ///< S: the input is [B, 3, S, S]
    std::vector<std::string> prompts;  ///< P prompts, fixed at export; labels index them
};

struct SegmenterSpec {
    std::int64_t input_size = 0;  ///< S: the input is [B, 3, S, S]
    std::int64_t mask_size = 0;   ///< M: masks are [K, M, M] logits over the S x S input
};

/// A tensor expectation: dtype and dims (-1 = any size), named for messages ("B", "N", "4").
struct TensorSpec {
    std::string name;
    std::string dtype;
    std::vector<std::int64_t> dims;
    std::vector<std::string> dim_names;
};

/// The declared attributes and methods (contract, input_size, prompts / mask_size).
[[nodiscard]] DetectorSpec check_detector_module(const Module& module);
[[nodiscard]] SegmenterSpec check_segmenter_module(const Module& module);

/// The tensor `spec.name` of outputs, checked; throws ContractError naming what is wrong.
ValuePtr expect_output(const Outputs& outputs, const std::string& method, const TensorSpec& spec);

/// The detector's outputs for a batch of `batch` images; returns N, the detections per image.
std::int64_t check_detector_outputs(const Outputs& outputs,
                                    std::int64_t batch,
                                    const DetectorSpec& spec);
/// The encoder's embeddings for `batch` images: returns their shape [B, C, h, w].
std::vector<std::int64_t> check_encoder_outputs(const Outputs& outputs, std::int64_t batch);
/// The decoder's masks and scores for k boxes.
void check_decoder_outputs(const Outputs& outputs, std::int64_t k, const SegmenterSpec& spec);

/// "float32 [1, 900, 4]".
[[nodiscard]] std::string describe(const TensorInfo& info);

}  // namespace zopp::nn
