// SPDX-License-Identifier: MIT
#include "zopp/lift/neighbourhood.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace zopp::lift {
namespace {

constexpr std::size_t kMaxK = 16;
constexpr int kKeyBits = 21;  // per axis: three axes fill 63 bits
constexpr std::int64_t kMaxCells = (std::int64_t{1} << kKeyBits) - 1;

std::uint64_t cell_key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << kKeyBits) |
           (static_cast<std::uint64_t>(z) << (2 * kKeyBits));
}

// A cell side that puts about k points in an occupied cell, whether the points fill a volume,
// lie on a surface (a LiDAR's view of an object) or along a line (one ring): the largest of the
// three spacings the bounding box allows, so that a search seldom visits more than one ring.
double cell_side_m(const Eigen::Vector3f& extent, std::size_t n, std::size_t k) {
    std::array<double, 3> e{extent[0], extent[1], extent[2]};
    std::sort(e.begin(), e.end(), std::greater<>());
    const double per_point = static_cast<double>(k) / static_cast<double>(n);
    const double side = std::max({e[0] * per_point, std::sqrt(e[0] * e[1] * per_point),
                                  std::cbrt(e[0] * e[1] * e[2] * per_point), 1e-6});
    return std::max(side, e[0] / static_cast<double>(kMaxCells - 1));
}

// The k smallest squared distances seen so far, ascending (insertion into a short array).
struct TopK {
    std::array<float, kMaxK> d2{};
    std::size_t size = 0;
    std::size_t k = 0;
    void add(float v) {
        if (size == k && v >= d2[k - 1]) return;
        std::size_t i = size < k ? size++ : k - 1;
        for (; i > 0 && d2[i - 1] > v; --i)
            d2[i] = d2[i - 1];
        d2[i] = v;
    }
};

// The grid over the points: cells of `side_m` from `lo`, `dims` cells per axis.
struct Grid {
    Eigen::Vector3f lo;
    double side_m = 0.0;
    double inv_side = 0.0;
    std::array<std::int64_t, 3> dims{};
    [[nodiscard]] std::int64_t coord(const Eigen::Vector3f& p, int a) const {
        const auto c = static_cast<std::int64_t>((static_cast<double>(p[a]) - lo[a]) * inv_side);
        return std::clamp<std::int64_t>(c, 0, dims[static_cast<std::size_t>(a)] - 1);
    }
};

// Hashes the points into the grid: ws.cells sorted by key, ws.keys / ws.start the occupied cells.
Grid build_grid(std::span<const Eigen::Vector3f> points, std::size_t k, KDistanceWorkspace& ws) {
    const std::size_t n = points.size();
    Grid g;
    g.lo = points[0];
    Eigen::Vector3f hi = points[0];
    for (const Eigen::Vector3f& p : points) {
        g.lo = g.lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    g.side_m = cell_side_m(hi - g.lo, n, k);
    g.inv_side = 1.0 / g.side_m;
    for (int a = 0; a < 3; ++a)
        g.dims[static_cast<std::size_t>(a)] = std::min<std::int64_t>(
            static_cast<std::int64_t>((static_cast<double>(hi[a]) - g.lo[a]) * g.inv_side) + 1,
            kMaxCells);
    ws.cells.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f& p = points[i];
        ws.cells[i] = {cell_key(g.coord(p, 0), g.coord(p, 1), g.coord(p, 2)),
                       static_cast<std::uint32_t>(i)};
    }
    std::sort(ws.cells.begin(), ws.cells.end());
    ws.keys.clear();
    ws.start.clear();
    for (std::size_t s = 0; s < n; ++s) {
        if (s == 0 || ws.cells[s].first != ws.cells[s - 1].first) {
            ws.keys.push_back(ws.cells[s].first);
            ws.start.push_back(static_cast<std::uint32_t>(s));
        }
    }
    ws.start.push_back(static_cast<std::uint32_t>(n));
    return g;
}

// Point s's squared distance to its k-th nearest other point: rings of cells at Chebyshev
// distance 0, 1, 2, ... from its cell; a point in ring r + 1 is at least r x side away, which
// ends the search once k points lie within that.
float kth_nearest_d2(std::span<const Eigen::Vector3f> points,
                     std::size_t s,
                     std::size_t k,
                     const Grid& g,
                     const KDistanceWorkspace& ws) {
    const Eigen::Vector3f& p = points[s];
    const std::array<std::int64_t, 3> c{g.coord(p, 0), g.coord(p, 1), g.coord(p, 2)};
    const std::int64_t max_ring = std::max({g.dims[0], g.dims[1], g.dims[2]});
    TopK top;
    top.k = k;
    auto visit = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        if (x < 0 || x >= g.dims[0]) return;
        const std::uint64_t key = cell_key(x, y, z);
        const auto it = std::lower_bound(ws.keys.begin(), ws.keys.end(), key);
        if (it == ws.keys.end() || *it != key) return;
        const auto cell = static_cast<std::size_t>(it - ws.keys.begin());
        for (std::uint32_t t = ws.start[cell]; t < ws.start[cell + 1]; ++t) {
            const std::uint32_t j = ws.cells[t].second;
            if (j != s) top.add((points[j] - p).squaredNorm());
        }
    };
    for (std::int64_t r = 0; r <= max_ring; ++r) {
        for (std::int64_t z = std::max<std::int64_t>(0, c[2] - r);
             z <= std::min(g.dims[2] - 1, c[2] + r); ++z) {
            for (std::int64_t y = std::max<std::int64_t>(0, c[1] - r);
                 y <= std::min(g.dims[1] - 1, c[1] + r); ++y) {
                if (r > 0 && std::abs(z - c[2]) < r && std::abs(y - c[1]) < r) {
                    visit(c[0] - r, y, z);  // an inner row of the shell: its two ends only
                    visit(c[0] + r, y, z);
                    continue;
                }
                for (std::int64_t x = c[0] - r; x <= c[0] + r; ++x)
                    visit(x, y, z);
            }
        }
        const double reach = static_cast<double>(r) * g.side_m;
        if (top.size == k && static_cast<double>(top.d2[k - 1]) <= reach * reach) break;
    }
    return top.d2[k - 1];
}

}  // namespace

double k_distance_quantile_m(std::span<const Eigen::Vector3f> points,
                             std::size_t k,
                             double q,
                             std::size_t max_samples,
                             KDistanceWorkspace& ws) {
    const std::size_t n = points.size();
    if (k > kMaxK) throw std::invalid_argument("k_distance_quantile_m: k above 16");
    if (k == 0 || n <= k || max_samples == 0) return 0.0;
    const Grid grid = build_grid(points, k, ws);
    const std::size_t step = (n + max_samples - 1) / max_samples;
    ws.samples.clear();
    for (std::size_t s = 0; s < n; s += step)
        ws.samples.push_back(kth_nearest_d2(points, s, k, grid, ws));
    const auto rank = static_cast<std::size_t>(
        std::clamp(q, 0.0, 1.0) * static_cast<double>(ws.samples.size() - 1) + 0.5);
    const auto mid = ws.samples.begin() + static_cast<std::ptrdiff_t>(rank);
    std::nth_element(ws.samples.begin(), mid, ws.samples.end());
    return std::sqrt(static_cast<double>(*mid));
}

}  // namespace zopp::lift
