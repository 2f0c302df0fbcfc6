// SPDX-License-Identifier: MIT
// The static path of box interpretation (paper 3.3.2): every frame's points aggregated in the
// world frame, the multi-frame support filter, an initial L-shape box with trimmed extents
// (outliers outside it dropped), the fit, one box carried into every observed frame and, by the
// static extension, into the frames whose returns fill it. Pure.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/interpret.hpp"
#include "zopp/boxes/track_out.hpp"

namespace zopp::boxes::detail {

/// The points inside the initial box of an aggregate (an L-shape on a stride subsample, its
/// extents trimmed and cut to the class's plausible size: trim.hpp); all of them when there are
/// too few to fit, or none is inside. prior: the class's (invalid: no size cut).
std::vector<Eigen::Vector3d> initial_box_inliers(const std::vector<Eigen::Vector3d>& all,
                                                 const completion::SizePrior& prior,
                                                 const BoxesConfig& config,
                                                 Scratch& s);

/// world: the track's points per observed frame in the world frame.
void process_static(const TrackPoints& track,
                    std::span<const std::vector<Eigen::Vector3d>> world,
                    std::span<const FrameContext> frames,
                    const BoxesConfig& config,
                    const completion::PointCompleter& completer,
                    Scratch& s,
                    TrackOut& out);

}  // namespace zopp::boxes::detail
