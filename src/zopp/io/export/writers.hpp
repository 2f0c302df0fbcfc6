// SPDX-License-Identifier: MIT
// The export writers, one per format (docs/exports.md gives each one's frame, box origin, size
// order and yaw convention). Each writes into out, an existing empty folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "zopp/io/export/export_run.hpp"

namespace zopp::io::exports {

using Out = std::filesystem::path;

void write_kitti_object(const ExportRun& run,
                        const ExportOptions& o,
                        const Out& out,
                        const ExportProgress& progress);
void write_kitti_tracking(const ExportRun& run,
                          const ExportOptions& o,
                          const Out& out,
                          const ExportProgress& progress);
void write_nuscenes(const ExportRun& run,
                    const ExportOptions& o,
                    const Out& out,
                    const ExportProgress& progress);
void write_waymo(const ExportRun& run,
                 const ExportOptions& o,
                 const Out& out,
                 const ExportProgress& progress);
void write_openpcdet(const ExportRun& run,
                     const ExportOptions& o,
                     const Out& out,
                     const ExportProgress& progress);
void write_openlabel(const ExportRun& run,
                     const ExportOptions& o,
                     const Out& out,
                     const ExportProgress& progress);
void write_xtreme1(const ExportRun& run,
                   const ExportOptions& o,
                   const Out& out,
                   const ExportProgress& progress);
void write_cvat(const ExportRun& run,
                const ExportOptions& o,
                const Out& out,
                const ExportProgress& progress);
void write_segments(const ExportRun& run,
                    const ExportOptions& o,
                    const Out& out,
                    const ExportProgress& progress);
void write_semantickitti(const ExportRun& run,
                         const ExportOptions& o,
                         const Out& out,
                         const ExportProgress& progress);
void write_lidarseg(const ExportRun& run,
                    const ExportOptions& o,
                    const Out& out,
                    const ExportProgress& progress);
/// The nuScenes sample token zopp gives a frame: 32 hex digits of two FNV-1a hashes of
/// "<sequence name>/<frame>" (stable across exports of the same sequence).
[[nodiscard]] std::string sample_token(const std::string& sequence_name, std::size_t frame);

/// A SemanticKITTI .label value: the raw class id (its moving-* id where moving) in the low 16
/// bits, the instance id in the high 16.
[[nodiscard]] std::uint32_t semantickitti_label(const core::PointLabel& label, bool moving);
/// A nuScenes-lidarseg value: the index of nuScenes' 32 general classes.
[[nodiscard]] std::uint8_t lidarseg_label(const core::PointLabel& label);

void write_mcap(const ExportRun& run,
                const ExportOptions& o,
                const Out& out,
                const ExportProgress& progress);

}  // namespace zopp::io::exports
