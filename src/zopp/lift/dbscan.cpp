// SPDX-License-Identifier: MIT
#include "zopp/lift/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "zopp/core/union_find.hpp"

namespace zopp::lift {
namespace {

// Below this many points the core test runs serially: per-instance clouds are small and are
// themselves clustered in parallel by the caller.
constexpr std::size_t kParallelMinPoints = 8192;

// Cells have side eps / sqrt(3), so any two points of one cell are within eps: a cell with
// min_points points holds only core points, and all core points of a cell belong to one cluster
// (the grid DBSCAN of Gunawan 2013). A point's eps-ball then lies within +-2 cells on each axis.
constexpr int kReach = 2;

constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

// The grid over the points' bounding box: cell coordinates, cell keys (x fastest) and the table
// that finds an occupied cell by its key. A dense table (grid key -> occupied cell) serves up to
// 2^22 cells, kept all-empty between calls (only the entries a call set are reset), so a small
// cloud in a big box costs no clearing; a hash table beyond.
struct Grid {
    Eigen::Vector3f lo;
    double inv_side = 0.0;
    std::int64_t dims[3] = {0, 0, 0};
    std::uint64_t num_cells = 0;
    bool dense = true;
    std::uint64_t hash_mask = 0;

    [[nodiscard]] std::int64_t coord(const Eigen::Vector3f& p, int a) const {
        const auto c = static_cast<std::int64_t>((static_cast<double>(p[a]) - lo[a]) * inv_side);
        return std::min(c, dims[a] - 1);
    }
    [[nodiscard]] std::uint64_t key_of(std::int64_t x, std::int64_t y, std::int64_t z) const {
        return static_cast<std::uint64_t>((z * dims[1] + y) * dims[0] + x);
    }
    [[nodiscard]] std::uint64_t key_of(const Eigen::Vector3f& p) const {
        return key_of(coord(p, 0), coord(p, 1), coord(p, 2));
    }
};

Grid make_grid(std::span<const Eigen::Vector3f> points, double eps_m) {
    Grid grid;
    grid.lo = points[0];
    Eigen::Vector3f hi = points[0];
    for (const Eigen::Vector3f& p : points) {
        if (!p.allFinite()) throw std::invalid_argument("dbscan: point is not finite");
        grid.lo = grid.lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const double side_m = eps_m / std::sqrt(3.0);
    grid.inv_side = 1.0 / side_m;
    for (int a = 0; a < 3; ++a) {
        const double cells =
            std::floor((static_cast<double>(hi[a]) - grid.lo[a]) * grid.inv_side) + 1.0;
        if (cells > 2e6) throw std::invalid_argument("dbscan: extent too large for eps");
        grid.dims[a] = static_cast<std::int64_t>(cells);
    }
    grid.num_cells = static_cast<std::uint64_t>(grid.dims[0]) *
                     static_cast<std::uint64_t>(grid.dims[1]) *
                     static_cast<std::uint64_t>(grid.dims[2]);
    grid.dense = grid.num_cells <= (1U << 22);
    return grid;
}

// With the dense table the occupied cells are numbered in order of first appearance while the
// points are counted, a linear pass with no sort (the order of the cells does not change any
// label: clusters are numbered by their lowest point index and border points take the lowest
// label).
void bucket_dense(std::span<const Eigen::Vector3f> points,
                  const Grid& grid_in,
                  DbscanWorkspace& ws) {
    const Grid grid = grid_in;  // a local copy: the stores below cannot alias it
    const std::size_t n = points.size();
    if (ws.dense_cell.size() < grid.num_cells) ws.dense_cell.resize(grid.num_cells, kEmpty);
    std::vector<std::uint32_t>& count = ws.counts;
    count.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t key = grid.key_of(points[i]);
        std::uint32_t c = ws.dense_cell[key];
        if (c == kEmpty) {
            c = static_cast<std::uint32_t>(ws.cell_keys.size());
            ws.dense_cell[key] = c;
            ws.cell_keys.push_back(key);
            count.push_back(0U);
        }
        ws.cell_of[i] = c;
        ++count[c];
    }
    std::uint32_t slot = 0;
    for (std::uint32_t& c : count) {
        ws.cell_start.push_back(slot);
        slot += c;
        c = ws.cell_start.back();  // now the cell's cursor
    }
    for (std::size_t i = 0; i < n; ++i)
        ws.order[count[ws.cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

// Beyond the dense table the (cell key, index) pairs are sorted and an open-addressing hash
// table (linear probing, at most half full) finds the cells.
void bucket_sorted(std::span<const Eigen::Vector3f> points, Grid& grid, DbscanWorkspace& ws) {
    const std::size_t n = points.size();
    ws.pairs.resize(n);
    const Grid keys = grid;  // a local copy: the stores below cannot alias it
    for (std::size_t i = 0; i < n; ++i)
        ws.pairs[i] = {keys.key_of(points[i]), static_cast<std::uint32_t>(i)};
    std::sort(ws.pairs.begin(), ws.pairs.end());
    for (std::size_t s = 0; s < n; ++s) {
        ws.order[s] = ws.pairs[s].second;
        if (s == 0 || ws.pairs[s].first != ws.pairs[s - 1].first) {
            ws.cell_keys.push_back(ws.pairs[s].first);
            ws.cell_start.push_back(static_cast<std::uint32_t>(s));
        }
        ws.cell_of[ws.pairs[s].second] = static_cast<std::uint32_t>(ws.cell_keys.size() - 1);
    }
    std::uint64_t size = 16;
    while (size < 2 * ws.cell_keys.size())
        size *= 2;
    grid.hash_mask = size - 1;
    ws.hash_cell.assign(size, kEmpty);
    for (std::size_t c = 0; c < ws.cell_keys.size(); ++c) {
        std::uint64_t h = (ws.cell_keys[c] * 0x9E3779B97F4A7C15ULL) >> 20;
        while (ws.hash_cell[h & grid.hash_mask] != kEmpty)
            ++h;
        ws.hash_cell[h & grid.hash_mask] = static_cast<std::uint32_t>(c);
    }
}

// Points grouped by cell, in index order within a cell: ws.order, ws.cell_of, ws.cell_keys and
// ws.cell_start (with the end slot).
void bucket_points(std::span<const Eigen::Vector3f> points, Grid& grid, DbscanWorkspace& ws) {
    const std::size_t n = points.size();
    ws.cell_of.resize(n);
    ws.order.resize(n);
    ws.cell_keys.clear();
    ws.cell_start.clear();
    if (grid.dense) {
        bucket_dense(points, grid, ws);
    } else {
        bucket_sorted(points, grid, ws);
    }
    ws.cell_start.push_back(static_cast<std::uint32_t>(n));
}

std::uint32_t find_cell(const Grid& grid, const DbscanWorkspace& ws, std::uint64_t key) {
    if (grid.dense) return ws.dense_cell[key];
    for (std::uint64_t h = (key * 0x9E3779B97F4A7C15ULL) >> 20;; ++h) {
        const std::uint32_t c = ws.hash_cell[h & grid.hash_mask];
        if (c == kEmpty || ws.cell_keys[c] == key) return c;
    }
}

// Each occupied cell's occupied neighbours within reach (itself included), found once and
// shared by the passes below and by all points of the cell. Leaves the dense table empty.
void find_near_cells(const Grid& grid_in, DbscanWorkspace& ws) {
    const Grid grid = grid_in;  // a local copy: the stores below cannot alias it
    const std::size_t num_occupied = ws.cell_keys.size();
    const std::int64_t* dims = grid.dims;
    ws.near_start.resize(num_occupied + 1);
    ws.near_cells.clear();
    for (std::size_t c = 0; c < num_occupied; ++c) {
        ws.near_start[c] = static_cast<std::uint32_t>(ws.near_cells.size());
        const std::uint64_t key = ws.cell_keys[c];
        const auto x = static_cast<std::int64_t>(key % static_cast<std::uint64_t>(dims[0]));
        const auto yz = static_cast<std::int64_t>(key / static_cast<std::uint64_t>(dims[0]));
        const std::int64_t y = yz % dims[1];
        const std::int64_t z = yz / dims[1];
        for (std::int64_t zz = std::max<std::int64_t>(0, z - kReach);
             zz <= std::min(dims[2] - 1, z + kReach); ++zz) {
            for (std::int64_t yy = std::max<std::int64_t>(0, y - kReach);
                 yy <= std::min(dims[1] - 1, y + kReach); ++yy) {
                for (std::int64_t xx = std::max<std::int64_t>(0, x - kReach);
                     xx <= std::min(dims[0] - 1, x + kReach); ++xx) {
                    const std::uint32_t other = find_cell(grid, ws, grid.key_of(xx, yy, zz));
                    if (other != kEmpty) ws.near_cells.push_back(other);
                }
            }
        }
    }
    ws.near_start[num_occupied] = static_cast<std::uint32_t>(ws.near_cells.size());
    if (grid.dense) {
        for (std::size_t c = 0; c < num_occupied; ++c)
            ws.dense_cell[ws.cell_keys[c]] = kEmpty;  // the table is empty again
    }
}

// Visits the occupied cells within reach of cell c; visit returns false to stop.
template <typename Visit>
void for_each_near_cell(const DbscanWorkspace& ws, std::uint32_t c, Visit&& visit) {
    for (std::uint32_t k = ws.near_start[c]; k < ws.near_start[c + 1]; ++k)
        if (!visit(ws.near_cells[k])) return;
}

bool within(std::span<const Eigen::Vector3f> points, float eps2, std::uint32_t i, std::uint32_t j) {
    return (points[i] - points[j]).squaredNorm() <= eps2;
}

bool has_core(const DbscanWorkspace& ws, std::uint32_t c) {
    return ws.core_start[c + 1] > ws.core_start[c];
}

// Core points: a neighbourhood (itself included) of at least min_points, counted with an
// early exit; a cell that alone holds min_points points needs no distance test at all.
void find_core_points(std::span<const Eigen::Vector3f> points,
                      float eps2,
                      std::size_t min_points,
                      DbscanWorkspace& ws) {
    const std::size_t n = points.size();
    ws.core.resize(n);
    auto core_range = [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint32_t c = ws.cell_of[i];
            if (ws.cell_start[c + 1] - ws.cell_start[c] >= min_points) {
                ws.core[i] = 1;
                continue;
            }
            std::size_t count = 0;
            for_each_near_cell(ws, c, [&](std::uint32_t other) {
                for (std::uint32_t s = ws.cell_start[other]; s < ws.cell_start[other + 1]; ++s) {
                    if (within(points, eps2, static_cast<std::uint32_t>(i), ws.order[s]) &&
                        ++count >= min_points) {
                        return false;
                    }
                }
                return true;
            });
            ws.core[i] = count >= min_points ? 1 : 0;
        }
    };
    if (n >= kParallelMinPoints) {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, n, 2048),
            [&](const tbb::blocked_range<std::size_t>& r) { core_range(r.begin(), r.end()); });
    } else {
        core_range(0, n);
    }
}

// Per occupied cell, its core points (slots, in order) compacted, and their bounding box.
void compact_core_points(std::span<const Eigen::Vector3f> points, DbscanWorkspace& ws) {
    const std::size_t num_occupied = ws.cell_keys.size();
    ws.core_start.assign(num_occupied + 1, 0U);
    ws.core_slots.clear();
    ws.cell_lo.resize(num_occupied);
    ws.cell_hi.resize(num_occupied);
    for (std::size_t c = 0; c < num_occupied; ++c) {
        ws.core_start[c] = static_cast<std::uint32_t>(ws.core_slots.size());
        Eigen::Vector3f clo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
        Eigen::Vector3f chi = -clo;
        for (std::uint32_t s = ws.cell_start[c]; s < ws.cell_start[c + 1]; ++s) {
            const std::uint32_t i = ws.order[s];
            if (ws.core[i] == 0) continue;
            ws.core_slots.push_back(i);
            clo = clo.cwiseMin(points[i]);
            chi = chi.cwiseMax(points[i]);
        }
        ws.cell_lo[c] = clo;
        ws.cell_hi[c] = chi;
    }
    ws.core_start[num_occupied] = static_cast<std::uint32_t>(ws.core_slots.size());
}

// True if some core point of cell a is within eps of some core point of cell b.
bool cells_linked(std::span<const Eigen::Vector3f> points,
                  float eps2,
                  const DbscanWorkspace& ws,
                  std::uint32_t a,
                  std::uint32_t b) {
    const Eigen::Vector3f gap =
        (ws.cell_lo[b] - ws.cell_hi[a]).cwiseMax(ws.cell_lo[a] - ws.cell_hi[b]).cwiseMax(0.0F);
    if (gap.squaredNorm() > eps2) return false;
    for (std::uint32_t s = ws.core_start[a]; s < ws.core_start[a + 1]; ++s)
        for (std::uint32_t t = ws.core_start[b]; t < ws.core_start[b + 1]; ++t)
            if (within(points, eps2, ws.core_slots[s], ws.core_slots[t])) return true;
    return false;
}

// Clusters: union-find over cells with core points, linked where their core points are.
void union_linked_cells(std::span<const Eigen::Vector3f> points, float eps2, DbscanWorkspace& ws) {
    const std::size_t num_occupied = ws.cell_keys.size();
    ws.parent.resize(num_occupied);
    for (std::size_t c = 0; c < num_occupied; ++c)
        ws.parent[c] = static_cast<std::uint32_t>(c);
    for (std::uint32_t c = 0; c < num_occupied; ++c) {
        if (!has_core(ws, c)) continue;
        for_each_near_cell(ws, c, [&](std::uint32_t other) {
            if (other <= c || !has_core(ws, other)) return true;
            const std::uint32_t a = core::find_root(ws.parent, c);
            const std::uint32_t b = core::find_root(ws.parent, other);
            if (a == b || !cells_linked(points, eps2, ws, c, other)) return true;
            core::link_roots(ws.parent, a, b);
            return true;
        });
    }
}

// Labels in order of each cluster's lowest point index.
void label_core_points(DbscanResult& result, DbscanWorkspace& ws) {
    ws.root_label.assign(ws.cell_keys.size(), -1);
    for (std::size_t i = 0; i < ws.core.size(); ++i) {
        if (ws.core[i] == 0) continue;
        const std::uint32_t root = core::find_root(ws.parent, ws.cell_of[i]);
        if (ws.root_label[root] < 0) ws.root_label[root] = result.num_clusters++;
        result.labels[i] = ws.root_label[root];
    }
}

// Border points: the lowest label among the clusters with a core point within eps.
void label_border_points(std::span<const Eigen::Vector3f> points,
                         float eps2,
                         DbscanResult& result,
                         DbscanWorkspace& ws) {
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (ws.core[i] != 0) continue;
        std::int32_t best = -1;
        for_each_near_cell(ws, ws.cell_of[i], [&](std::uint32_t other) {
            if (!has_core(ws, other)) return true;
            const std::int32_t label = ws.root_label[core::find_root(ws.parent, other)];
            if (best >= 0 && label >= best) return true;
            for (std::uint32_t s = ws.core_start[other]; s < ws.core_start[other + 1]; ++s) {
                if (within(points, eps2, static_cast<std::uint32_t>(i), ws.core_slots[s])) {
                    best = label;
                    break;
                }
            }
            return true;
        });
        result.labels[i] = best;
    }
}

}  // namespace

void dbscan(std::span<const Eigen::Vector3f> points,
            const DbscanConfig& config,
            DbscanResult& result,
            DbscanWorkspace& ws) {
    if (!(config.eps_m > 0.0)) throw std::invalid_argument("dbscan: eps_m must be positive");
    if (points.size() > std::numeric_limits<std::uint32_t>::max() - 1) {
        throw std::invalid_argument("dbscan: too many points");
    }
    result.labels.assign(points.size(), -1);
    result.num_clusters = 0;
    if (points.empty()) return;
    Grid grid = make_grid(points, config.eps_m);
    bucket_points(points, grid, ws);
    find_near_cells(grid, ws);
    const auto eps2 = static_cast<float>(config.eps_m * config.eps_m);
    find_core_points(points, eps2, std::max<std::size_t>(config.min_points, 1), ws);
    compact_core_points(points, ws);
    union_linked_cells(points, eps2, ws);
    label_core_points(result, ws);
    label_border_points(points, eps2, result, ws);
}

}  // namespace zopp::lift
