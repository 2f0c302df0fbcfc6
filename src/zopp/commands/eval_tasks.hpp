// SPDX-License-Identifier: MIT
// zopp eval's tasks, one file each: eval_boxes.cpp (det, track), eval_points.cpp (seg),
// eval_occupancy.cpp (occ) and eval_association.cpp (assoc). evaluate.cpp runs them on one
// sequence or pools them over a dataset. Internal to zopp::commands.
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/eval/occupancy_metrics.hpp"
#include "zopp/eval/segmentation.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::commands::detail {

using Json = nlohmann::json;
using pipeline::for_frames;
using pipeline::ProgressBar;

/// Detection and tracking of one region: everything ("det", "track") or, with fov_cameras, only
/// the cameras' field of view (the paper's dagger: "det_camera", "track_camera").
[[nodiscard]] Json evaluate_boxes(const std::vector<core::Track>& all_gt_tracks,
                                  const std::vector<core::Track>& all_pred_tracks,
                                  std::size_t frame_count,
                                  bool det,
                                  bool track,
                                  bool waymo_strict,
                                  std::span<const core::CameraSensor> fov_cameras,
                                  const std::string& suffix);

/// Per-class IoU by class name; class 0 ("free") left out where skip_free.
[[nodiscard]] Json class_iou_json(const std::array<eval::ClassIoU, core::kNumClasses>& per_class,
                                  bool skip_free);

/// The seg confusion matrices of a sequence (or, merged, of a dataset).
struct PointsTotals {
    eval::ConfusionMatrix all;
    eval::ConfusionMatrix in_view;
    bool with_cameras = false;
};

[[nodiscard]] PointsTotals accumulate_points(const io::SequenceReader& sequence,
                                             const std::filesystem::path& gt_dir,
                                             const std::filesystem::path& pred_dir,
                                             bool show_progress);
[[nodiscard]] Json points_json(const PointsTotals& totals);

/// Adds part into total, in call order (a reproducible floating-point sum).
void merge_occupancy(const eval::OccupancyAccumulator& part, eval::OccupancyAccumulator& total);
/// Each frame's accumulator, to be summed in frame order by the caller.
[[nodiscard]] std::vector<eval::OccupancyAccumulator> occupancy_per_frame(
    std::size_t n,
    const std::filesystem::path& gt_dir,
    const std::filesystem::path& pred_dir,
    bool show_progress);
[[nodiscard]] Json occupancy_json(const eval::OccupancyAccumulator& total);

/// The assoc task: 2D mask tracks and their global ids against gt/masks.
[[nodiscard]] Json evaluate_association(const io::SequenceReader& sequence,
                                        const std::filesystem::path& gt_dir,
                                        const std::filesystem::path& pred_dir,
                                        bool show_progress);

}  // namespace zopp::commands::detail
