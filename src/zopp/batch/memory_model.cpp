// SPDX-License-Identifier: MIT
#include "zopp/batch/memory_model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace zopp::batch {

MemoryModel fit_memory_model(std::span<const MemorySample> samples) {
    MemoryModel model;
    if (samples.empty()) return model;
    model.measured = true;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    std::uint64_t min_frames = UINT64_MAX, max_frames = 0;
    for (const MemorySample& s : samples) {
        const double x = static_cast<double>(s.frames), y = static_cast<double>(s.peak_bytes);
        n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
        min_frames = std::min(min_frames, s.frames);
        max_frames = std::max(max_frames, s.frames);
        model.largest_peak_bytes = std::max(model.largest_peak_bytes, s.peak_bytes);
    }
    const double denominator = n * sxx - sx * sx;
    if (min_frames != max_frames && denominator > 0) {
        model.per_frame_bytes = std::max(0.0, (n * sxy - sx * sy) / denominator);
        model.base_bytes = std::max(0.0, (sy - model.per_frame_bytes * sx) / n);
    } else {
        model.base_bytes = static_cast<double>(model.largest_peak_bytes);
    }
    return model;
}

std::uint64_t estimate_job_bytes(const MemoryModel& model,
                                 std::uint64_t frames,
                                 std::uint64_t unmeasured_bytes) {
    if (!model.measured) return unmeasured_bytes;
    const double fit = model.base_bytes + model.per_frame_bytes * static_cast<double>(frames);
    // A 25% margin: peaks vary with the scene (points per frame, objects), not only its length.
    const double estimate = 1.25 * fit;
    return std::max(static_cast<std::uint64_t>(estimate), model.largest_peak_bytes);
}

std::uint64_t parse_memory_size(const std::string& text, const char* option) {
    std::size_t used = 0;
    double value = -1;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    double unit = 1;
    const std::string suffix = text.substr(used);
    if (suffix == "K" || suffix == "k") unit = 1024.0;
    if (suffix == "M" || suffix == "m") unit = 1024.0 * 1024;
    if (suffix == "G" || suffix == "g") unit = 1024.0 * 1024 * 1024;
    if (suffix == "T" || suffix == "t") unit = 1024.0 * 1024 * 1024 * 1024;
    if (used == 0 || !(value > 0) || !std::isfinite(value) || (!suffix.empty() && unit == 1))
        throw std::invalid_argument(std::string(option) +
                                    ": expected a size such as 16G or 512M, got '" + text + "'");
    return static_cast<std::uint64_t>(value * unit);
}

}  // namespace zopp::batch
