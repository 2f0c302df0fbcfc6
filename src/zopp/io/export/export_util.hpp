// SPDX-License-Identifier: MIT
// Small helpers the export writers share: number formatting, binary records, and the
// per-frame parallel loop (errors reported for the lowest frame, whatever the thread count).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_run.hpp"

namespace zopp::io::exports {

/// printf-style text (for the fixed-precision columns of text formats).
template <typename... Args>
[[nodiscard]] std::string format_text(const char* format, Args... args) {
    char buffer[512];
    const int n = std::snprintf(buffer, sizeof(buffer), format, args...);
    return std::string(buffer, static_cast<std::size_t>(n < 0 ? 0 : n));
}

/// A value's bytes appended to out (little-endian machines only, as every zopp binary format).
template <typename T>
void append_bytes(std::vector<std::uint8_t>& out, const T& value) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    out.insert(out.end(), p, p + sizeof(T));
}

/// The points moved by T_to_vehicle (float32 x, y, z, intensity records).
[[nodiscard]] inline core::PointCloud transform_cloud(const core::SE3& T_to_vehicle,
                                                      const core::PointCloud& cloud) {
    core::PointCloud out;
    out.points.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d p = T_to_vehicle * Eigen::Vector3f(cloud.xyz(i));
        out.points[i] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z()), cloud.points[i].intensity};
    }
    return out;
}

/// Runs job(frame) for every frame in parallel; the InputError of the lowest frame is thrown
/// once all have run. progress gets the fraction of frames done (called under a lock).
template <typename Job>
void for_each_frame(std::size_t frames, const ExportProgress& progress, const Job& job) {
    std::vector<std::optional<InputError>> errors(frames);
    std::size_t done = 0;
    std::mutex progress_mutex;
    tbb::parallel_for(std::size_t{0}, frames, [&](std::size_t f) {
        try {
            job(f);
        } catch (const InputError& error) {
            errors[f] = error;
        }
        const std::lock_guard lock(progress_mutex);
        ++done;
        if (progress) progress(static_cast<double>(done) / static_cast<double>(frames));
    });
    for (const auto& error : errors)
        if (error) throw *error;
}

}  // namespace zopp::io::exports
