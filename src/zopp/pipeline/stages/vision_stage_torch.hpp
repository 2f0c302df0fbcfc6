// SPDX-License-Identifier: MIT
// vision.backend=torch (paper 3.1.1 natively): text prompts in, tracked 2D masks out, with a
// detector and a segmenter that meet docs/vision.md's contracts, run through the libtorch
// plugin (zopp::nn) and tracked per camera by vision::MaskTracker. Writes exactly what the
// other backends write: masks/<CAMERA>/NNNNNN.png, NNNNNN_semantic.png, masks/vision_tracks.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/pipeline/stage.hpp"
#include "zopp/vision/detections.hpp"
#include "zopp/vision/mask_tracker.hpp"
#include "zopp/vision/oracle.hpp"

namespace zopp::pipeline {

struct TorchVisionConfig {
    std::filesystem::path detector;   ///< vision.detector: a zopp-detector/1 TorchScript file
    std::filesystem::path segmenter;  ///< vision.segmenter: a zopp-segmenter/1 file
    std::string device = "cpu";       ///< vision.device: cpu | cuda
    vision::DetectionConfig detection;
    vision::TrackerConfig tracker;
};

/// The torch backend's keys of the vision section, with their defaults.
[[nodiscard]] nlohmann::json torch_vision_defaults();
/// vision section -> config (missing keys take the defaults).
[[nodiscard]] TorchVisionConfig torch_vision_config(const nlohmann::json& vision);

/// Runs the backend over the sequence into masks_out.
void run_torch_vision(StageContext& context,
                      const TorchVisionConfig& config,
                      const std::vector<vision::Prompt>& prompts,
                      const std::filesystem::path& masks_out);

/// "size:mtime" of a file, "" if it does not exist (fingerprints of inputs outside the run).
[[nodiscard]] std::string file_stamp(const std::filesystem::path& path);

}  // namespace zopp::pipeline
