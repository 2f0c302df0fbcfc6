// SPDX-License-Identifier: MIT
// Pinhole camera with optional radial-tangential ("plumb bob", Brown-Conrady) distortion, in the
// OpenCV convention: camera axes x right, y down, z forward; pixel centres at integer
// coordinates, so the image spans [-0.5, width - 0.5) x [-0.5, height - 0.5).
#pragma once

#include <optional>

#include <Eigen/Core>

namespace zopp::core {

/// Focal lengths and principal point, in pixels.
struct Intrinsics {
    double fx = 0.0;
    double fy = 0.0;
    double cx = 0.0;
    double cy = 0.0;
};

enum class DistortionModel {
    kNone,              ///< an ideal pinhole (rectified images: nuScenes, KITTI)
    kRadialTangential,  ///< k1, k2, p1, p2, k3 as in OpenCV and Waymo's calibration
};

/// Distortion coefficients, in the order OpenCV and Waymo store them.
struct Distortion {
    DistortionModel model = DistortionModel::kNone;
    double k1 = 0.0;
    double k2 = 0.0;
    double p1 = 0.0;
    double p2 = 0.0;
    double k3 = 0.0;
};

/// A calibrated camera. Construction precomputes the radius up to which the distortion
/// polynomial is monotonic: beyond it the polynomial folds back, and points far outside the field
/// of view would land inside the image (a classic source of ghost labels), so they are rejected.
class PinholeCamera {
  public:
    PinholeCamera(int width_px,
                  int height_px,
                  const Intrinsics& intrinsics,
                  const Distortion& distortion = {});

    [[nodiscard]] int width_px() const { return width_px_; }
    [[nodiscard]] int height_px() const { return height_px_; }
    [[nodiscard]] const Intrinsics& intrinsics() const { return intrinsics_; }
    [[nodiscard]] const Distortion& distortion() const { return distortion_; }

    /// Projects a point in camera coordinates to a sub-pixel position. Empty if the point is not
    /// in front of the camera (z <= min_depth_m) or lies where the distortion model is invalid.
    /// The pixel may still be outside the image: test with in_image().
    [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera,
                                                         double min_depth_m = 1e-3) const;

    /// The camera-frame point at depth depth_m (its z) that projects to pixel.
    [[nodiscard]] Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth_m) const;

    /// True if the pixel position falls on a pixel of the image.
    [[nodiscard]] bool in_image(const Eigen::Vector2d& pixel) const {
        return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_px_ - 0.5 &&
               pixel.y() < height_px_ - 0.5;
    }

    /// Normalised image coordinates (x/z, y/z) to distorted normalised coordinates.
    [[nodiscard]] Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
    /// The inverse of distort(), by Gauss-Newton from the distorted point.
    [[nodiscard]] Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const;

    /// Squared normalised radius beyond which distortion is not monotonic (infinity if never).
    [[nodiscard]] double max_valid_radius2() const { return max_valid_radius2_; }

  private:
    int width_px_;
    int height_px_;
    Intrinsics intrinsics_;
    Distortion distortion_;
    double max_valid_radius2_;
};

}  // namespace zopp::core
