// SPDX-License-Identifier: MIT
// Point completion before box fitting (paper 3.3.1). The paper uses a learned network (PointNet
// encoder, CLIP class embedding, attention-based generators); zopp keeps completion behind this
// interface and ships a geometric, label-free default:
//   - aggregation over the track (done by the caller: a static object's frames are merged in the
//     world frame before completion, so every viewpoint contributes);
//   - mirror symmetry about the object's long axis: vehicles, riders and pedestrians are close to
//     left-right symmetric, so the visible side, mirrored about the centre line, stands in for
//     the hidden one;
//   - class size priors place that centre line when only one side is seen, and (optionally) a
//     front-back mirror when only one end is seen, so the completed extent reaches the class's
//     typical size.
// A learned completer (a later issue) implements the same interface.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/taxonomy.hpp"

namespace zopp::completion {

/// Typical size of a class (length along the heading, width, height) and its spread (standard
/// deviations), in metres. A spread of 0 means "unknown": users take kDefaultSpreadFraction of
/// the size.
struct SizePrior {
    double length_m = 0.0;
    double width_m = 0.0;
    double height_m = 0.0;
    double length_sd_m = 0.0;
    double width_sd_m = 0.0;
    double height_sd_m = 0.0;
    [[nodiscard]] bool valid() const { return length_m > 0.0 && width_m > 0.0; }
};

/// The spread assumed where none is known, as a fraction of the size. No published spread was
/// found for the table below; a tenth is about the difference between a compact and a large
/// car's length (4.2 against 4.9 m), and only orders the evidence: the learned log priors
/// (boxes/learned_priors.hpp) carry measured spreads.
inline constexpr double kDefaultSpreadFraction = 0.1;

/// A prior with every unknown spread filled in (kDefaultSpreadFraction of its size).
[[nodiscard]] SizePrior with_spreads(SizePrior prior);

/// Defaults: published class mean sizes (docs/boxes.md, "Size priors", gives each source):
/// mmdetection3d's Lyft Level 5 class mean sizes for the vehicle classes, pedestrians, bicycles
/// and motorcycles, its Waymo cyclist mean for bicyclists. Used where a log has too few
/// well-observed objects of a class to learn its own.
[[nodiscard]] std::array<SizePrior, core::kNumClasses> default_size_priors();

struct CompletionConfig {
    bool enabled = true;
    std::string method = "geometric";  ///< the only method today
    bool mirror_long_axis = true;      ///< left-right symmetry about the long axis
    bool mirror_short_axis = true;     ///< front-back symmetry, placed with the prior length
    bool use_size_priors = true;       ///< place the mirror axes with the class priors
    double prior_fraction = 0.95;      ///< completed extent = this fraction of the prior
    std::array<SizePrior, core::kNumClasses> priors = default_size_priors();
};

/// One object sample, in an object-aligned frame: x along the long axis, y across, z up (any
/// origin). The viewpoints are the sensor positions (same frame, x and y) that saw the points.
struct CompletionRequest {
    core::ClassId class_id = core::ClassId::kUnlabeled;
    std::span<const Eigen::Vector3d> points;
    std::span<const Eigen::Vector2d> viewpoints;
    /// The class's size in this log when known (learned from its well-observed objects); the
    /// completer's configured prior otherwise.
    std::optional<SizePrior> prior{};
};

struct CompletionResult {
    std::vector<Eigen::Vector3d> points;  ///< the input points plus the completed ones
    bool completed_width = false;
    bool completed_length = false;
};

class PointCompleter {
  public:
    virtual ~PointCompleter() = default;
    [[nodiscard]] virtual CompletionResult complete(const CompletionRequest& request) const = 0;
};

/// The geometric completer described above. Throws std::invalid_argument for an unknown method.
[[nodiscard]] std::unique_ptr<PointCompleter> make_completer(const CompletionConfig& config);

/// A completer that returns its input (completion disabled).
[[nodiscard]] std::unique_ptr<PointCompleter> make_identity_completer();

}  // namespace zopp::completion
