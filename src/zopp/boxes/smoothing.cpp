// SPDX-License-Identifier: MIT
#include "zopp/boxes/smoothing.hpp"

#include <algorithm>

#include <Eigen/Dense>

namespace zopp::boxes {

namespace {

// Least-squares line p(t) = a + b (t - t_i) over the window, evaluated at t_i. Excludes the
// centre itself so that an outlier does not pull its own reference.
bool window_line(std::span<const double> t,
                 std::span<const Eigen::Vector2d> p,
                 std::size_t i,
                 std::size_t half,
                 Eigen::Vector2d& at_i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(p.size() - 1, i + half);
    double n = 0.0, st = 0.0, stt = 0.0;
    Eigen::Vector2d sp = Eigen::Vector2d::Zero(), stp = Eigen::Vector2d::Zero();
    for (std::size_t j = lo; j <= hi; ++j) {
        if (j == i) continue;
        const double dt = t[j] - t[i];
        n += 1.0;
        st += dt;
        stt += dt * dt;
        sp += p[j];
        stp += dt * p[j];
    }
    if (n < 2.0) return false;
    const double det = n * stt - st * st;
    if (det <= 1e-12) return false;
    // Intercept at dt = 0.
    at_i = (stt * sp - st * stp) / det;
    return true;
}

}  // namespace

SmoothedTrajectory smooth_trajectory(std::span<const double> times_s,
                                     std::span<const Eigen::Vector2d> centers_m,
                                     const SmoothingConfig& config) {
    SmoothedTrajectory out;
    const std::size_t n = centers_m.size();
    out.position_m.assign(centers_m.begin(), centers_m.end());
    out.velocity_mps.assign(n, Eigen::Vector2d::Zero());
    if (n == 0) return out;

    // 1. Linear fit: replace centres far off the line of their neighbours.
    std::vector<Eigen::Vector2d> z(centers_m.begin(), centers_m.end());
    if (n >= 5 && config.linear_fit_half_window >= 1) {
        for (std::size_t i = 0; i < n; ++i) {
            Eigen::Vector2d line;
            if (!window_line(times_s, centers_m, i, config.linear_fit_half_window, line)) continue;
            if ((centers_m[i] - line).norm() > config.linear_fit_outlier_m) {
                z[i] = line;
                ++out.outliers_replaced;
            }
        }
    }
    if (n == 1) return out;

    // 2. Constant-velocity Kalman filter, state (x, y, vx, vy), then the RTS smoother.
    using Vec4 = Eigen::Matrix<double, 4, 1>;
    using Mat4 = Eigen::Matrix<double, 4, 4>;
    std::vector<Vec4> xf(n), xp(n);
    std::vector<Mat4> pf(n), pp(n), f(n);
    const double r = config.measurement_sigma_m * config.measurement_sigma_m;
    const double q = config.process_accel_mps2 * config.process_accel_mps2;
    Vec4 x;
    x << z[0].x(), z[0].y(), 0.0, 0.0;
    Mat4 p = Mat4::Zero();
    p(0, 0) = p(1, 1) = r;
    p(2, 2) = p(3, 3) = 100.0;  // velocity unknown at the start (10 m/s sigma)
    for (std::size_t i = 0; i < n; ++i) {
        Mat4 fi = Mat4::Identity();
        if (i > 0) {
            const double dt = std::max(1e-6, times_s[i] - times_s[i - 1]);
            fi(0, 2) = fi(1, 3) = dt;
            Mat4 qi = Mat4::Zero();
            const double dt2 = dt * dt, dt3 = dt2 * dt / 2.0, dt4 = dt2 * dt2 / 4.0;
            qi(0, 0) = qi(1, 1) = dt4 * q;
            qi(0, 2) = qi(2, 0) = qi(1, 3) = qi(3, 1) = dt3 * q;
            qi(2, 2) = qi(3, 3) = dt2 * q;
            x = fi * x;
            p = fi * p * fi.transpose() + qi;
        }
        f[i] = fi;
        xp[i] = x;
        pp[i] = p;
        // Update with the position measurement (H = [I 0]).
        const Eigen::Matrix2d s = p.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
        const Eigen::Matrix<double, 4, 2> k = p.leftCols<2>() * s.inverse();
        x = x + k * (z[i] - x.head<2>());
        p = p - k * p.topRows<2>();
        xf[i] = x;
        pf[i] = p;
    }
    // RTS backward pass.
    Vec4 xs = xf[n - 1];
    Mat4 ps = pf[n - 1];
    out.position_m[n - 1] = xs.head<2>();
    out.velocity_mps[n - 1] = xs.tail<2>();
    for (std::size_t i = n - 1; i-- > 0;) {
        const Mat4 c = pf[i] * f[i + 1].transpose() * pp[i + 1].inverse();
        xs = xf[i] + c * (xs - xp[i + 1]);
        ps = pf[i] + c * (ps - pp[i + 1]) * c.transpose();
        out.position_m[i] = xs.head<2>();
        out.velocity_mps[i] = xs.tail<2>();
    }
    return out;
}

}  // namespace zopp::boxes
