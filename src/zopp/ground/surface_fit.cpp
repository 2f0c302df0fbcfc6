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
// zz (u, v the cell indices), so that any window's normal equations cost 10 x 4 loads.
constexpr std::size_t kMoments = 10;
using Moments = std::array<double, kMoments>;

Moments cell_moments(std::size_t i, std::size_t j, double h) {
    const double u = static_cast<double>(i);
    const double v = static_cast<double>(j);
    return {1.0, u, v, u * u, u * v, v * v, h, u * h, v * h, h * h};
}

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
            const Moments m = cell_moments(i, j, on ? static_cast<double>(z[k]) : 0.0);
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

// A plane z = mz + gu (u - mu) + gv (v - mv) and its mean squared residual.
struct Plane {
    double mu = 0.0, mv = 0.0, mz = 0.0, gu = 0.0, gv = 0.0, mse_m2 = 0.0;
    [[nodiscard]] double at(double u, double v) const { return mz + gu * (u - mu) + gv * (v - mv); }
};

// The least-squares plane of a window's moments (n = m[0] >= 1), grade clamped to max_grade.
Plane solve_plane(const Moments& m, double max_grade) {
    const double n = m[0];
    Plane p;
    // Moments about the window's centroid, so that the intercept is the mean height there.
    p.mu = m[1] / n;
    p.mv = m[2] / n;
    p.mz = m[6] / n;
    const double suu = m[3] - n * p.mu * p.mu;
    const double suv = m[4] - n * p.mu * p.mv;
    const double svv = m[5] - n * p.mv * p.mv;
    const double suz = m[7] - n * p.mu * p.mz;
    const double svz = m[8] - n * p.mv * p.mz;
    const double szz = m[9] - n * p.mz * p.mz;
    // A small ridge keeps a window whose cells lie on one line (one ring's arc) level across it.
    const double ridge = 1e-3 * n;
    const double a11 = suu + ridge;
    const double a22 = svv + ridge;
    const double det = a11 * a22 - suv * suv;
    p.gu = (a22 * suz - suv * svz) / det;
    p.gv = (a11 * svz - suv * suz) / det;
    const double grade = std::hypot(p.gu, p.gv);
    if (grade > max_grade) {
        p.gu *= max_grade / grade;
        p.gv *= max_grade / grade;
    }
    const double rss = szz - 2.0 * (p.gu * suz + p.gv * svz) + p.gu * p.gu * suu +
                       2.0 * p.gu * p.gv * suv + p.gv * p.gv * svv;
    p.mse_m2 = std::max(0.0, rss / n);
    return p;
}

// The kept cells of each row, by column (compressed rows), for the windows that straddle.
struct KeptRows {
    std::vector<std::size_t> start;  ///< ny + 1 offsets into cols
    std::vector<std::size_t> cols;
};

KeptRows kept_rows(std::span<const float> z,
                   std::span<const std::uint8_t> keep,
                   std::size_t nx,
                   std::size_t ny) {
    KeptRows r;
    r.start.assign(ny + 1, 0);
    for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i)
            if (keep[j * nx + i] != 0 && std::isfinite(z[j * nx + i])) r.cols.push_back(i);
        r.start[j + 1] = r.cols.size();
    }
    return r;
}

struct Window {
    std::size_t ia, ja, ib, jb;  ///< cells [ia, ib) x [ja, jb)
};

// The window's ground where its kept cells straddle two levels (a road ring and a hedge or a
// verge standing a metre above it, both passed by the cone far from the dense near road): the
// ground is the lower level, as nothing is seen below the ground (pits and ghosts are gone).
// Seeds: the cells below the least-squares plane (the plane keeps the grade, so a slope's
// downhill half is not taken for a lower level); then, twice at most, the plane of the cells
// at most tol above the seeds' plane (every cell below it included).
Plane lower_level(const Plane& all,
                  std::span<const float> z,
                  std::size_t nx,
                  const KeptRows& rows,
                  const Window& w,
                  double tol_m,
                  double max_grade) {
    Plane p = all;
    double above_m = 0.0;  // the first pass: the cells below the plane
    for (int pass = 0; pass < 3; ++pass) {
        Moments m{};
        for (std::size_t j = w.ja; j < w.jb; ++j) {
            const auto first = rows.cols.begin() + static_cast<std::ptrdiff_t>(rows.start[j]);
            const auto last = rows.cols.begin() + static_cast<std::ptrdiff_t>(rows.start[j + 1]);
            for (auto it = std::lower_bound(first, last, w.ia); it != last && *it < w.ib; ++it) {
                const double h = static_cast<double>(z[j * nx + *it]);
                if (h - p.at(static_cast<double>(*it), static_cast<double>(j)) > above_m) continue;
                const Moments c = cell_moments(*it, j, h);
                for (std::size_t q = 0; q < kMoments; ++q)
                    m[q] += c[q];
            }
        }
        if (m[0] < 3.0 - 0.5) return p;  // fewer than 3 cells fix no plane: keep the last
        p = solve_plane(m, max_grade);
        above_m = tol_m;
    }
    return p;
}

// The plane of the window's kept cells, evaluated at cell (i0, j0); false if too few cells.
bool window_plane(const std::vector<double>& s,
                  const KeptRows& rows,
                  std::span<const float> z,
                  std::size_t nx,
                  std::size_t ny,
                  std::size_t i0,
                  std::size_t j0,
                  std::size_t r,
                  std::size_t min_cells,
                  double max_grade,
                  double tol_m,
                  float& out) {
    const std::size_t w = nx + 1;
    const Window win{i0 >= r ? i0 - r : 0, j0 >= r ? j0 - r : 0, std::min(nx, i0 + r + 1),
                     std::min(ny, j0 + r + 1)};
    Moments m{};
    for (std::size_t q = 0; q < kMoments; ++q)
        m[q] = s[(win.jb * w + win.ib) * kMoments + q] - s[(win.ja * w + win.ib) * kMoments + q] -
               s[(win.jb * w + win.ia) * kMoments + q] + s[(win.ja * w + win.ia) * kMoments + q];
    if (m[0] < static_cast<double>(min_cells) - 0.5) return false;
    Plane p = solve_plane(m, max_grade);
    // One surface within tol (RMS under tol / 2): the plane stands. Otherwise the lower level.
    if (p.mse_m2 > 0.25 * tol_m * tol_m) p = lower_level(p, z, nx, rows, win, tol_m, max_grade);
    out = static_cast<float>(p.at(static_cast<double>(i0), static_cast<double>(j0)));
    return true;
}

}  // namespace

std::vector<float> fill_planes(std::span<const float> z,
                               std::span<const std::uint8_t> keep,
                               std::size_t nx,
                               std::size_t ny,
                               std::size_t min_cells,
                               double max_grade,
                               double tol_m) {
    std::vector<float> out(nx * ny, std::numeric_limits<float>::quiet_NaN());
    const std::vector<double> s = moment_tables(z, keep, nx, ny);
    const std::size_t total = static_cast<std::size_t>(s[((ny) * (nx + 1) + nx) * kMoments]);
    if (total == 0) return out;
    const std::size_t need = std::min(std::max<std::size_t>(min_cells, 1), total);
    const std::size_t r_max = std::max(nx, ny);
    const KeptRows kept = kept_rows(z, keep, nx, ny);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny), [&](const auto& rows) {
        for (std::size_t j = rows.begin(); j < rows.end(); ++j) {
            for (std::size_t i = 0; i < nx; ++i) {
                for (std::size_t r = 1;; r *= 2) {
                    if (window_plane(s, kept, z, nx, ny, i, j, r, need, max_grade, tol_m,
                                     out[j * nx + i]) ||
                        r > r_max)
                        break;
                }
            }
        }
    });
    return out;
}

}  // namespace zopp::ground
