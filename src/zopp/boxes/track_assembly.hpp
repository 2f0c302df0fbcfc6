// SPDX-License-Identifier: MIT
// Tracks from per-point labels: one track per instance id, its frames in order, its class the
// majority over its points' thing classes (points of stuff classes carry no vote; a rider
// claims the track of its bicycle or motorcycle). Pure: the boxes stage reads the labels.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/interpret.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"

namespace zopp::boxes {

using ClassVotes = std::array<std::size_t, core::kNumClasses>;

/// One frame's labelled points: per instance id its points (vehicle frame) and class votes.
struct FrameInstances {
    std::map<std::uint32_t, std::vector<Eigen::Vector3d>> objects;
    std::map<std::uint32_t, ClassVotes> votes;
    std::size_t labeled_points = 0;
};

/// The points of `cloud` with an instance id, grouped (labels[k] is cloud[k]'s label).
[[nodiscard]] FrameInstances group_instances(std::span<const core::PointXYZI> cloud,
                                             std::span<const core::PointLabel> labels);

/// The class of a track from its points' votes: the thing class with most votes (ties: the
/// lowest id), a rider class whenever riders make a tenth of the thing votes (a rider and its
/// bicycle share one instance, as in Waymo's cyclist box); kUnlabeled without a thing vote.
[[nodiscard]] core::ClassId track_class(const ClassVotes& votes);

struct AssembledTracks {
    std::vector<TrackPoints> tracks;  ///< by increasing id
    std::size_t object_points = 0;    ///< labelled points over all frames
    std::size_t stuff_instances = 0;  ///< instance ids on stuff points only: no track
};

/// Tracks from every frame's instances (frame k = frames[k]); the frames are emptied (their
/// points are moved into the tracks).
[[nodiscard]] AssembledTracks assemble_tracks(std::span<FrameInstances> frames);

}  // namespace zopp::boxes
