// SPDX-License-Identifier: MIT
// Label types shared by ground truth and predictions: tracked boxes and per-point labels
// (docs/formats.md, boxes.json and points/NNNNNN.bin).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zopp/core/box.hpp"
#include "zopp/core/taxonomy.hpp"

namespace zopp::core {

enum class MotionState : std::uint8_t { kStatic, kDynamic };

/// Why an elongated object's length axis lies where it does, where the view decided it
/// (boxes/axis_choice.hpp): each hypothesis' cost, in squared class standard deviations (lower
/// is likelier; a margin under 1 is a near tie). boxes.json's optional per-box "axis".
struct AxisScores {
    double cost_chosen = 0.0;       ///< the chosen hypothesis' cost
    double cost_other = 0.0;        ///< the other one's (the length along the other side)
    bool longer_is_length = true;   ///< the chosen length is the longer observed side
    bool hidden_tie_break = false;  ///< every face short past the cap: the tie-break applied
};

/// One box of a track, in the vehicle frame of its frame.
struct TrackBox {
    std::size_t frame = 0;
    Box3 box;
    double score = 1.0;
    std::uint32_t num_points = 0;  ///< LiDAR points inside the box
    std::uint8_t difficulty = 0;   ///< 1 or 2 (Waymo L1/L2) in ground truth; 0 = not given
    /// The long-axis choice's scores, where the view chose the axis (a box of a fit without a
    /// motion direction); absent elsewhere.
    std::optional<AxisScores> axis{};
};

/// An object over time: one id, one class, one motion state, its boxes in frame order.
struct Track {
    std::uint32_t id = 0;  ///< > 0; 0 means "no instance" in per-point labels
    ClassId class_id = ClassId::kUnlabeled;
    MotionState motion = MotionState::kStatic;
    std::vector<TrackBox> boxes;
};

/// The label of one LiDAR point: the on-disk record of points/NNNNNN.bin (8 bytes).
struct PointLabel {
    std::uint16_t class_id = 0;     ///< a ClassId value
    std::uint16_t reserved = 0;     ///< written as 0
    std::uint32_t instance_id = 0;  ///< a Track id, 0 = none
};
static_assert(sizeof(PointLabel) == 8, "PointLabel must match the 8-byte on-disk record");

}  // namespace zopp::core
