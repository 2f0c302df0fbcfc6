// SPDX-License-Identifier: MIT
// World-frame trajectory smoothing of a dynamic track (paper 3.3: "the trajectory is smoothed by
// linear fitting and Kalman filter in the global coordinate"): a sliding-window linear fit first
// replaces centres that jump off their neighbours' line (misfits of single frames), then a
// constant-velocity Kalman filter with a Rauch-Tung-Striebel backward pass (offline, so every
// frame uses past and future) gives positions and velocities.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace zopp::boxes {

struct SmoothingConfig {
    std::size_t linear_fit_half_window = 3;  ///< frames each side of the line fit (paper silent)
    double linear_fit_outlier_m = 0.6;       ///< a centre this far off the local line is replaced
    double process_accel_mps2 = 2.0;         ///< white-acceleration noise of the CV model
    double measurement_sigma_m = 0.15;       ///< per-frame centre noise of the box fits
};

struct SmoothedTrajectory {
    std::vector<Eigen::Vector2d> position_m;
    std::vector<Eigen::Vector2d> velocity_mps;
    std::size_t outliers_replaced = 0;
};

/// times_s strictly increasing, one per centre. Any length (one centre gives zero velocity).
[[nodiscard]] SmoothedTrajectory smooth_trajectory(std::span<const double> times_s,
                                                   std::span<const Eigen::Vector2d> centers_m,
                                                   const SmoothingConfig& config);

}  // namespace zopp::boxes
