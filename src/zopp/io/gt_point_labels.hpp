// SPDX-License-Identifier: MIT
// Per-point truth labels derived from truth boxes, for the datasets that have boxes but no
// point labels (AV2, KITTI, a generic rig with boxes.json): each point takes the class and track
// id of the first box that contains it (docs/datasets.md). Shared by the converters so that they
// all label the same way. sequence.json's optional "gt_point_labels" says how gt/points/ was made.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/sequence.hpp"

namespace zopp::io {

/// sequence.json's gt_point_labels: per-point labels from the dataset's own annotation
/// (nuScenes lidarseg), or the points inside the truth boxes (this file's labelling).
inline constexpr std::string_view kPointLabelsAnnotated = "annotated";
inline constexpr std::string_view kPointLabelsFromBoxes = "from_boxes";

/// write_sequence_info() with "gt_point_labels": gt_point_labels added (one of the two above).
void write_sequence_info(const std::filesystem::path& sequence,
                         const core::SequenceInfo& info,
                         std::string_view gt_point_labels);

/// sequence.json's gt_point_labels, or "" where the field is absent (older sequences, the
/// synthetic drive). Throws InputError if it is present and not one of the two values.
[[nodiscard]] std::string read_gt_point_labels(const std::filesystem::path& sequence);

/// A truth box of one frame, in that frame's vehicle frame (the frame the points are in).
struct LabelBox {
    core::Box3 box;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    std::uint32_t instance_id = 0;  ///< the track id in gt/boxes.json
};

/// Appends one label per point of cloud to labels: the first box (in boxes' order) that contains
/// the point, boundary included; {0, 0} (unlabeled, no instance) outside every box.
void append_labels_from_boxes(const core::PointCloud& cloud,
                              const std::vector<LabelBox>& boxes,
                              std::vector<core::PointLabel>& labels);

/// The boxes of frame in tracks (the tracks of a gt/boxes.json), in track order.
[[nodiscard]] std::vector<LabelBox> label_boxes_of_frame(const std::vector<core::Track>& tracks,
                                                         std::size_t frame);

/// Sets num_points of every box of frame in tracks to the points of clouds (all the frame's
/// LiDARs) inside it, boundary included (overlapping boxes count a point in each).
void count_points_in_boxes(const std::vector<core::PointCloud>& clouds,
                           std::size_t frame,
                           std::vector<core::Track>& tracks);

}  // namespace zopp::io
