// SPDX-License-Identifier: MIT
#include "zopp/core/camera.hpp"

#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace zopp::core {
namespace {

// Radial factor 1 + k1 r^2 + k2 r^4 + k3 r^6.
double radial_factor(const Distortion& d, double r2) {
    return 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
}

// The first r^2 at which the distorted radius r * radial_factor(r^2) stops growing, scanned on a
// fine grid up to r = 4 (a 76 degree half-angle: wider lenses need a fisheye model anyway).
double first_fold_radius2(const Distortion& d) {
    if (d.model == DistortionModel::kNone) return std::numeric_limits<double>::infinity();
    constexpr double kMaxRadius = 4.0;
    constexpr int kSteps = 4000;
    double previous = 0.0;
    for (int i = 1; i <= kSteps; ++i) {
        const double r = kMaxRadius * i / kSteps;
        const double distorted_r = r * radial_factor(d, r * r);
        if (distorted_r <= previous) {
            const double r_valid = kMaxRadius * (i - 1) / kSteps;
            return r_valid * r_valid;
        }
        previous = distorted_r;
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace

PinholeCamera::PinholeCamera(int width_px,
                             int height_px,
                             const Intrinsics& intrinsics,
                             const Distortion& distortion)
    : width_px_(width_px),
      height_px_(height_px),
      intrinsics_(intrinsics),
      distortion_(distortion),
      max_valid_radius2_(first_fold_radius2(distortion)) {}

Eigen::Vector2d PinholeCamera::distort(const Eigen::Vector2d& n) const {
    if (distortion_.model == DistortionModel::kNone) return n;
    const Distortion& d = distortion_;
    const double x = n.x();
    const double y = n.y();
    const double r2 = x * x + y * y;
    const double radial = radial_factor(d, r2);
    return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
            y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Eigen::Vector2d PinholeCamera::undistort(const Eigen::Vector2d& distorted) const {
    if (distortion_.model == DistortionModel::kNone) return distorted;
    const Distortion& d = distortion_;
    Eigen::Vector2d n = distorted;
    for (int iteration = 0; iteration < 30; ++iteration) {
        const double x = n.x();
        const double y = n.y();
        const double r2 = x * x + y * y;
        const double radial = radial_factor(d, r2);
        const double dradial_dr2 = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);
        const Eigen::Vector2d residual = distort(n) - distorted;
        Eigen::Matrix2d jacobian;
        jacobian(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
        jacobian(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
        jacobian(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
        jacobian(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
        const Eigen::Vector2d step = jacobian.lu().solve(residual);
        n -= step;
        if (step.squaredNorm() < 1e-24) break;
    }
    return n;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p_camera,
                                                      double min_depth_m) const {
    if (!(p_camera.z() > min_depth_m)) return std::nullopt;  // also rejects NaN
    const Eigen::Vector2d normalized = p_camera.head<2>() / p_camera.z();
    if (normalized.squaredNorm() > max_valid_radius2_) return std::nullopt;
    const Eigen::Vector2d distorted = distort(normalized);
    return Eigen::Vector2d(intrinsics_.fx * distorted.x() + intrinsics_.cx,
                           intrinsics_.fy * distorted.y() + intrinsics_.cy);
}

Eigen::Vector3d PinholeCamera::unproject(const Eigen::Vector2d& pixel, double depth_m) const {
    const Eigen::Vector2d distorted((pixel.x() - intrinsics_.cx) / intrinsics_.fx,
                                    (pixel.y() - intrinsics_.cy) / intrinsics_.fy);
    const Eigen::Vector2d normalized = undistort(distorted);
    return {normalized.x() * depth_m, normalized.y() * depth_m, depth_m};
}

}  // namespace zopp::core
