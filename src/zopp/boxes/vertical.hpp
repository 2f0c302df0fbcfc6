// SPDX-License-Identifier: MIT
// The vertical extent of a box (paper 3.3.2 leaves it to the points): the bottom on the local
// ground, the height from each view's interval (the highest return, and the next beam above it
// as a ceiling: height.hpp, beams.hpp) and the class's height distribution where the top is
// clipped or unseen. Pure.
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/boxes/fit.hpp"
#include "zopp/boxes/height.hpp"
#include "zopp/boxes/interpret.hpp"

namespace zopp::boxes::detail {

/// What one frame says of the ground under an object (vehicle frame of `frame`): the ground
/// model's height under the footprint's centre (none without a model; the model is valid at
/// every range: cells the object shadows, or that hold walls and hedges, take the plane of the
/// road around them), how far from there its evidence lies, and the floor the beam below the
/// object's lowest return puts under it (beam_floor.hpp; -infinity without beams).
struct GroundEvidence {
    std::optional<double> ground;
    double evidence_radius_m = std::numeric_limits<double>::infinity();
    double ground_sd_m = std::numeric_limits<double>::infinity();  ///< GroundModel::height_sd_m
    double beam_floor_z = -std::numeric_limits<double>::infinity();
};
GroundEvidence ground_near(const FrameContext& frame,
                           const Eigen::Vector2d& center_vehicle,
                           std::span<const Eigen::Vector3d> points_vehicle,
                           const BoxesConfig& config);

// The bottom goes down to the ground when the lowest point is near it, or when the object is of
// a class that stands on the ground and its top is within 1.5 typical heights of it (only the
// roof of a car behind another car is seen). With bottom_beam_interval, where the ground under
// the object was not seen (a plane carried from farther than ground.seen_radius_m), the
// object's own returns and beams bound its bottom: it lies between the beam floor less the
// body's clearance and the lowest return, equally likely anywhere there (the lowest return falls
// anywhere on the lower body between two beams); the ground model's height is a normal prior
// with the model's spread (ground::PlaneSpread), and the bottom is that prior's mean truncated
// to the interval (beam_floor.hpp). Not where that ground lies below the floor (the beam below
// was stopped before the object: its lower part is hidden).
double box_bottom(double z_min,
                  double z_max,
                  const GroundEvidence& evidence,
                  double prior_height_m,
                  const BoxesConfig& config);

// The height interval one view gives (height.hpp): at least the highest return above the
// bottom; at most where the next beam above that return passes (the object would have returned
// it). Without beam elevations, the returns alone (at most the highest return too), except for
// a few-point view, which says nothing of the top.
HeightInterval view_height(std::span<const Eigen::Vector3d> points_vehicle,
                           double bottom_z,
                           const FrameContext& frame,
                           const BoxesConfig& config);

// One height per object from its views' intervals and its class's height distribution.
double object_height(std::span<const HeightInterval> views,
                     core::ClassId class_id,
                     const BoxesConfig& config,
                     BoxesCounts& counts);

// The vertical extent of a static object: per observed frame its bottom (vehicle frame) from the
// frame's own returns and ground, and the height interval of that view; one height from all
// views; the world bottom (for the frames it is extended into) the median of the frames'.
struct StaticVertical {
    std::vector<double> bottom_vehicle;
    std::vector<char> grounded;
    double bottom_world = 0.0;
    double height = 0.0;
};
StaticVertical static_vertical(const TrackPoints& track,
                               std::span<const FrameContext> frames,
                               const Fit& fit,
                               const BoxesConfig& config,
                               BoxesCounts& counts);

}  // namespace zopp::boxes::detail
