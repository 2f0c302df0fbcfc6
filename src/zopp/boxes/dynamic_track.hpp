// SPDX-License-Identifier: MIT
// The dynamic path of box interpretation (paper 3.3.2): per frame a fit whose long axis follows
// the direction of travel (motion direction: the smoothed centroids, and the ICP steps for
// elongated objects), one anchor size per track from the distribution of the initial fits,
// each frame refitted with the anchor (pushed away from the sensor behind the visible faces),
// the centres smoothed in the world frame, the heading resolved from the motion; then the
// dynamic extension. Pure.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/motion.hpp"
#include "zopp/boxes/track_out.hpp"

namespace zopp::boxes::detail {

/// Direction of travel per observed frame (world frame, rad), from the smoothed centroids and
/// from the ICP steps; frames without enough speed take the nearest moving frame's.
struct TravelDirections {
    std::vector<std::optional<double>> direction;      ///< centroids, else the ICP's
    std::vector<std::optional<double>> direction_icp;  ///< the ICP steps' alone
};
TravelDirections travel_directions(const TrackPoints& track,
                                   const MotionEstimate& motion,
                                   std::span<const std::vector<Eigen::Vector3d>> world,
                                   std::span<const double> times,
                                   const BoxesConfig& config);

/// world: the track's points per observed frame in the world frame.
void process_dynamic(const TrackPoints& track,
                     const MotionEstimate& motion,
                     std::span<const std::vector<Eigen::Vector3d>> world,
                     std::span<const FrameContext> frames,
                     const BoxesConfig& config,
                     const completion::PointCompleter& completer,
                     Scratch& s,
                     TrackOut& out);

}  // namespace zopp::boxes::detail
