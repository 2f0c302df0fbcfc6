// SPDX-License-Identifier: MIT
// The vision stage's parts, shared by its files: vision_stage.cpp (the stage and its backend
// choice), vision_stage_config.cpp (the section's defaults, prompts and noise profiles),
// vision_stage_oracle.cpp and vision_stage_import.cpp (two of the backends; the third is
// vision_stage_torch.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/core/image.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/error.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/stage.hpp"
#include "zopp/vision/oracle.hpp"

namespace zopp::pipeline::vision_detail {

/// vision.backend; auto: the oracle where the sequence has gt/masks, else an error saying what
/// to configure.
enum class VisionBackend { kAuto, kOracle, kImport, kTorch };
/// vision.import_format; auto: zopp's layout where DIR/tracks.json exists, else SAM-Track's.
enum class ImportFormat { kAuto, kZopp, kSamTrack };

/// The vision section's keys of the backend choice, the oracle and the import (the noise
/// profiles and the torch backend's keys have their own tables).
struct VisionSettings {
    VisionBackend backend = VisionBackend::kAuto;
    std::string profile = "samtrack";   ///< the oracle's noise profile, a key of vision.profiles
    std::uint64_t seed = 1;             ///< the oracle's random seed
    std::filesystem::path import_path;  ///< the import's folder of 2D results
    ImportFormat import_format = ImportFormat::kAuto;
};

/// The vision section's defaults: the oracle's and the import's keys, the built-in noise
/// profiles and the torch backend's keys.
[[nodiscard]] nlohmann::json vision_defaults();
/// The section's settings (missing keys: the defaults). Throws io::InputError naming
/// "vision.KEY" on a wrong type or an unknown name.
[[nodiscard]] VisionSettings vision_settings_from(const nlohmann::json& section);

// for_frames, with a failed write (a full disk, a folder removed under us) an InputError that
// names the file like every other error.
template <typename Job>
void for_frames_writing(std::size_t n, ProgressBar* progress, const Job& job) {
    for_frames(n, progress, [&](std::size_t f) {
        try {
            job(f);
        } catch (const std::filesystem::filesystem_error& error) {
            throw io::InputError(error.path1(), "cannot write: " + error.code().message());
        }
    });
}

/// One frame's masks of one camera into masks_dir (the semantic one where not empty).
void write_frame_masks(const std::filesystem::path& masks_dir,
                       const core::CameraSensor& camera,
                       std::size_t frame,
                       const core::Image16& instance,
                       const core::Image8& semantic);

/// The oracle: an emulated SAM-Track run from gt/masks into masks_out.
void run_oracle(StageContext& context,
                const vision::OracleConfig& oracle,
                const std::filesystem::path& masks_out);

/// Import of zopp's own masks layout (DIR/tracks.json + DIR/<CAMERA>/NNNNNN.png).
void import_zopp(StageContext& context,
                 const std::filesystem::path& dir,
                 const std::filesystem::path& masks_out);

/// Import of SAM-Track's output (DIR/<CAMERA>/NNNNN.png + objects.json).
void import_samtrack(StageContext& context,
                     const std::filesystem::path& dir,
                     const std::vector<vision::Prompt>& prompts,
                     const std::filesystem::path& masks_out);

}  // namespace zopp::pipeline::vision_detail
