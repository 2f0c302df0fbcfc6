// SPDX-License-Identifier: MIT
#include "zopp/ground/surface_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace zopp::ground {

void drop_pits(std::vector<float>& z, std::size_t nx, std::size_t ny, double depth_m) {
    const std::vector<float> in = z;  // decisions on the input, not on cells already dropped
    std::array<float, 8> near{};
    for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i) {
            const float c = in[j * nx + i];
            if (std::isnan(c)) continue;
            std::size_t count = 0;
            for (std::size_t dj = 0; dj < 3; ++dj) {
                for (std::size_t di = 0; di < 3; ++di) {
                    if ((di == 1 && dj == 1) || i + di < 1 || j + dj < 1) continue;
                    const std::size_t ii = i + di - 1;
                    const std::size_t jj = j + dj - 1;
                    if (ii >= nx || jj >= ny) continue;
                    const float v = in[jj * nx + ii];
                    if (!std::isnan(v)) near[count++] = v;
                }
            }
            if (count < 3) continue;
            const auto mid = near.begin() + static_cast<std::ptrdiff_t>(count / 2);
            std::nth_element(near.begin(), mid, near.begin() + static_cast<std::ptrdiff_t>(count));
            if (static_cast<double>(*mid) - c > depth_m)
                z[j * nx + i] = std::numeric_limits<float>::quiet_NaN();
        }
    }
}

std::vector<float> lower_envelope(std::span<const float> z,
                                  std::size_t nx,
                                  std::size_t ny,
                                  double slope_per_cell_m) {
    const auto inf = std::numeric_limits<float>::infinity();
    std::vector<float> e(z.size());
    for (std::size_t k = 0; k < z.size(); ++k)
        e[k] = std::isnan(z[k]) ? inf : z[k];
    const auto a = static_cast<float>(slope_per_cell_m);
    const auto d = static_cast<float>(slope_per_cell_m * std::sqrt(2.0));
    auto at = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
        if (i < 0 || j < 0 || i >= static_cast<std::ptrdiff_t>(nx) ||
            j >= static_cast<std::ptrdiff_t>(ny))
            return inf;
        return e[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)];
    };
    const auto sx = static_cast<std::ptrdiff_t>(nx);
    const auto sy = static_cast<std::ptrdiff_t>(ny);
    for (std::ptrdiff_t j = 0; j < sy; ++j) {  // forward: the neighbours already visited
        for (std::ptrdiff_t i = 0; i < sx; ++i) {
            float& v = e[static_cast<std::size_t>(j * sx + i)];
            v = std::min({v, at(i - 1, j) + a, at(i - 1, j - 1) + d, at(i, j - 1) + a,
                          at(i + 1, j - 1) + d});
        }
    }
    for (std::ptrdiff_t j = sy - 1; j >= 0; --j) {  // backward: the mirror neighbours
        for (std::ptrdiff_t i = sx - 1; i >= 0; --i) {
            float& v = e[static_cast<std::size_t>(j * sx + i)];
            v = std::min({v, at(i + 1, j) + a, at(i + 1, j + 1) + d, at(i, j + 1) + a,
                          at(i - 1, j + 1) + d});
        }
    }
    return e;
}

namespace {

// Summed-area tables of the plane-fit moments of the kept cells: 1, u, v, uu, uv, vv, z, uz, vz,
// zz (u, v the cell indices), so that any window's normal equations and residual cost 10 x 4
// loads.
constexpr std::size_t kMoments = 10;

std::vector<double> moment_tables(std::span<const float> z,
                                  std::span<const std::uint8_t> keep,
                                  std::size_t nx,
                                  std::size_t ny) {
    const std::size_t w = nx + 1;
    std::vector<double> s(w * (ny + 1) * kMoments, 0.0);
    for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i) {
            const std::size_t k = j * nx + i;
            const bool on = keep[k] != 0 && std::isfinite(z[k]);
            const double u = static_cast<double>(i);
            const double v = static_cast<double>(j);
            const double h = on ? static_cast<double>(z[k]) : 0.0;
            const std::array<double, kMoments> m = {1.0,   u, v,     u * u, u * v,
                                                    v * v, h, u * h, v * h, h * h};
            double* out = &s[((j + 1) * w + i + 1) * kMoments];
            const double* left = &s[((j + 1) * w + i) * kMoments];
            const double* up = &s[(j * w + i + 1) * kMoments];
            const double* diag = &s[(j * w + i) * kMoments];
            for (std::size_t q = 0; q < kMoments; ++q)
                out[q] = (on ? m[q] : 0.0) + left[q] + up[q] - diag[q];
        }
    }
    return s;
}

struct WindowPlane {
    double height_m = 0.0;
    double rms_m = 0.0;        ///< RMS residual of the window's kept cells about the plane
    double carry_cells = 0.0;  ///< from the kept cells' centroid to the cell
};

// The plane of the window's kept cells, evaluated at cell (i0, j0); false if too few cells.
bool window_plane(const std::vector<double>& s,
                  std::size_t nx,
                  std::size_t ny,
                  std::size_t i0,
                  std::size_t j0,
                  std::size_t r,
                  std::size_t min_cells,
                  double max_grade,
                  WindowPlane& out) {
    const std::size_t w = nx + 1;
    const std::size_t ia = i0 >= r ? i0 - r : 0;
    const std::size_t ja = j0 >= r ? j0 - r : 0;
    const std::size_t ib = std::min(nx, i0 + r + 1);
    const std::size_t jb = std::min(ny, j0 + r + 1);
    std::array<double, kMoments> m{};
    for (std::size_t q = 0; q < kMoments; ++q)
        m[q] = s[(jb * w + ib) * kMoments + q] - s[(ja * w + ib) * kMoments + q] -
               s[(jb * w + ia) * kMoments + q] + s[(ja * w + ia) * kMoments + q];
    const double n = m[0];
    if (n < static_cast<double>(min_cells) - 0.5) return false;
    // Moments about the window's centroid, so that the intercept is the mean height there.
    const double mu = m[1] / n;
    const double mv = m[2] / n;
    const double mz = m[6] / n;
    const double suu = m[3] - n * mu * mu;
    const double suv = m[4] - n * mu * mv;
    const double svv = m[5] - n * mv * mv;
    const double suz = m[7] - n * mu * mz;
    const double svz = m[8] - n * mv * mz;
    // A small ridge keeps a window whose cells lie on one line (one ring's arc) level across it.
    const double ridge = 1e-3 * n;
    const double a11 = suu + ridge;
    const double a22 = svv + ridge;
    const double det = a11 * a22 - suv * suv;
    double gu = (a22 * suz - suv * svz) / det;
    double gv = (a11 * svz - suv * suz) / det;
    const double grade = std::hypot(gu, gv);
    if (grade > max_grade) {
        gu *= max_grade / grade;
        gv *= max_grade / grade;
    }
    const double du = static_cast<double>(i0) - mu, dv = static_cast<double>(j0) - mv;
    out.height_m = mz + gu * du + gv * dv;
    out.carry_cells = std::hypot(du, dv);
    // Sum of (z - mz - gu (u - mu) - gv (v - mv))^2 from the centred moments.
    const double szz = m[9] - n * mz * mz;
    const double ss =
        szz - 2.0 * (gu * suz + gv * svz) + gu * gu * suu + 2.0 * gu * gv * suv + gv * gv * svv;
    out.rms_m = std::sqrt(std::max(0.0, ss) / n);
    return true;
}

// The spread of the cell's height (fill_planes): the window's residual, the plane's own error
// and a grade change over the distance from the cells' centroid, independent.
std::uint8_t spread_cm(const WindowPlane& p, const PlaneSpread& s) {
    const double sd = std::hypot(p.rms_m, s.plane_sd_m, s.grade_sd * p.carry_cells * s.cell_m);
    return static_cast<std::uint8_t>(std::min(255.0, std::ceil(100.0 * sd)));
}

}  // namespace

std::vector<float> fill_planes(std::span<const float> z,
                               std::span<const std::uint8_t> keep,
                               std::size_t nx,
                               std::size_t ny,
                               std::size_t min_cells,
                               double max_grade,
                               std::span<std::uint8_t> radius_cells,
                               std::span<std::uint8_t> sd_cm,
                               const PlaneSpread& spread) {
    std::vector<float> out(nx * ny, std::numeric_limits<float>::quiet_NaN());
    const std::vector<double> s = moment_tables(z, keep, nx, ny);
    const std::size_t total = static_cast<std::size_t>(s[((ny) * (nx + 1) + nx) * kMoments]);
    if (total == 0) return out;
    const std::size_t need = std::min(std::max<std::size_t>(min_cells, 1), total);
    const std::size_t r_max = std::max(nx, ny);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny), [&](const auto& rows) {
        for (std::size_t j = rows.begin(); j < rows.end(); ++j) {
            for (std::size_t i = 0; i < nx; ++i) {
                for (std::size_t r = 1;; r *= 2) {
                    const std::size_t k = j * nx + i;
                    WindowPlane p;
                    const bool fitted = window_plane(s, nx, ny, i, j, r, need, max_grade, p);
                    if (fitted) {
                        out[k] = static_cast<float>(p.height_m);
                        if (!radius_cells.empty())
                            radius_cells[k] =
                                static_cast<std::uint8_t>(std::min<std::size_t>(r, 255));
                        if (!sd_cm.empty()) sd_cm[k] = spread_cm(p, spread);
                    }
                    if (fitted || r > r_max) break;
                }
            }
        }
    });
    return out;
}

}  // namespace zopp::ground
