// SPDX-License-Identifier: MIT
// How much memory a job will take, from what finished jobs took: the local executor starts a
// job only if the running jobs' estimates plus its own stay under --max-memory. Pure.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace zopp::batch {

struct MemorySample {
    std::uint64_t frames = 0;
    std::uint64_t peak_bytes = 0;  ///< the job's peak resident set
};

/// peak ~ base + per_frame * frames, fitted by least squares over the samples (per_frame
/// clamped at 0: memory does not shrink with length). With fewer than two distinct frame counts
/// the slope is unknown and taken as 0 (zopp's stages stream frames: docs/batch.md measures a
/// flat curve), base = the largest peak.
struct MemoryModel {
    bool measured = false;  ///< false: no sample yet
    double base_bytes = 0;
    double per_frame_bytes = 0;
    std::uint64_t largest_peak_bytes = 0;
};

[[nodiscard]] MemoryModel fit_memory_model(std::span<const MemorySample> samples);

/// The estimate for a job of `frames` frames (0: unknown): 1.25 x the model, never below the
/// largest peak seen; `unmeasured_bytes` (--job-memory) while nothing has been measured.
[[nodiscard]] std::uint64_t estimate_job_bytes(const MemoryModel& model,
                                               std::uint64_t frames,
                                               std::uint64_t unmeasured_bytes);

/// "16G", "512M", "1.5T", "800K" (binary units) or a plain byte count. Throws
/// std::invalid_argument naming option.
[[nodiscard]] std::uint64_t parse_memory_size(const std::string& text, const char* option);

}  // namespace zopp::batch
