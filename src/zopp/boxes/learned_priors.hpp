// SPDX-License-Identifier: MIT
// Size priors learned from the log itself (label-free): the well-observed objects of an
// elongated class (vehicles, riders: dense, near, seen at a corner so that both faces show
// whole) give that log's footprint distribution of the class (length and width, with spread;
// the height stays the table's, see learned_priors.cpp), which completion, anchors and the
// long-axis choice then use. A fixed table (completion::default_size_priors) is the prior that
// the log's objects move (a normal-normal update, learned_priors.cpp), and all there is where a
// log has none: one table cannot hold for every dataset (nuScenes' large vehicles, 5 m vans,
// KITTI's narrow cars). Pure.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "zopp/completion/completion.hpp"
#include "zopp/core/taxonomy.hpp"

namespace zopp::boxes {

struct TrackPoints;
struct FrameContext;

struct LearnedPriorConfig {
    bool enabled = true;
    /// A view counts with at least this many returns: at 30 m a 32-beam sensor puts about 100
    /// returns on a car; sparser views lose their edges to the beam spacing.
    std::size_t min_points = 100;
    /// ... and this near (m, centre from the sensor): farther, the azimuth step alone (0.2
    /// degrees on common sensors) shortens each face by a tenth of a metre or more.
    double max_range_m = 30.0;
    /// Both faces must be seen at least this squarely (cos^2 of the angle between each face's
    /// normal and the line of sight; 0.1 is 18 degrees off the face): an end-on or side-on view
    /// hides the extent that runs away from the sensor.
    double min_squareness = 0.1;
    /// The objects' own spread is used from this many objects on (a median absolute deviation
    /// of three resists one occluded or merged object); fewer: the table's spread. The mean
    /// moves from the table's toward the objects' with every object (learned_priors.cpp).
    std::size_t min_objects = 3;
};

/// What was learned for one class (for run.json).
struct LearnedClass {
    std::size_t objects = 0;        ///< well-observed objects of the class in the log
    bool learned = false;           ///< at least one object: the prior moved toward the log's
    completion::SizePrior prior{};  ///< the prior in use (learned, or the table's with spreads)
};

using LearnedPriors = std::array<LearnedClass, core::kNumClasses>;

/// tracks: per frame the track's points (vehicle frame) after the per-frame outlier removal.
[[nodiscard]] LearnedPriors learn_size_priors(
    std::span<const TrackPoints> tracks,
    std::span<const FrameContext> frames,
    const std::array<completion::SizePrior, core::kNumClasses>& table,
    const LearnedPriorConfig& config);

}  // namespace zopp::boxes
