// SPDX-License-Identifier: MIT
// Decode steps 1-3: the candidates of the frame, their per-voxel lists, the static surfaces.
#include <algorithm>
#include <cmath>
#include <utility>

#include "zopp/occupancy/decode.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

// The tiles (indices into scene.world.tiles) that the grid's box, placed in the world,
// overlaps.
std::vector<std::size_t> overlapping_tiles(const Scene& scene, const core::SE3& T_world_vehicle) {
    const core::GridSpec& spec = scene.spec;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
    for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d c((corner & 1) ? spec.max_m.x() : spec.min_m.x(),
                                (corner & 2) ? spec.max_m.y() : spec.min_m.y(),
                                (corner & 4) ? spec.max_m.z() : spec.min_m.z());
        const Eigen::Vector3d w = T_world_vehicle * c - scene.origin;
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
    }
    const std::vector<Tile>& tiles = scene.world.tiles;
    std::vector<std::size_t> out;
    const auto tx0 = static_cast<std::int64_t>(std::floor(lo.x() / kTileM));
    const auto tx1 = static_cast<std::int64_t>(std::floor(hi.x() / kTileM));
    const auto ty0 = static_cast<std::int64_t>(std::floor(lo.y() / kTileM));
    const auto ty1 = static_cast<std::int64_t>(std::floor(hi.y() / kTileM));
    for (std::int64_t tx = tx0; tx <= tx1; ++tx) {
        auto it =
            std::lower_bound(tiles.begin(), tiles.end(), std::pair{tx, ty0},
                             [](const Tile& t, const std::pair<std::int64_t, std::int64_t>& k) {
                                 return t.x != k.first ? t.x < k.first : t.y < k.second;
                             });
        for (; it != tiles.end() && it->x == tx && it->y <= ty1; ++it)
            out.push_back(static_cast<std::size_t>(it - tiles.begin()));
    }
    return out;
}

// A candidate outside the grid is only marked invalid: nothing reads the rest of it.
void place(const Surfel& surfel,
           const Eigen::Matrix3f& R,
           const Eigen::Vector3f& mean,
           std::uint32_t box,
           const core::OccupancyGrid& grid,
           Candidate& c) {
    const auto voxel = grid.spec.voxel_of(mean.cast<double>());
    c.valid = voxel.has_value();
    if (!c.valid) return;
    c.voxel = static_cast<std::uint32_t>(grid.index((*voxel)[0], (*voxel)[1], (*voxel)[2]));
    c.mean = mean;
    c.outward = R * surfel.outward;
    c.covariance = R * surfel.covariance * R.transpose();
    c.hits = surfel.hits;
    c.votes = surfel.votes;
    c.cls = surfel.cls;
    c.box = box;
}

// Per voxel, the list of its candidates (linked in candidate order: deterministic).
void link_voxels(std::size_t voxels, Workspace& work) {
    work.head.assign(voxels, -1);
    for (std::size_t i = 0; i < work.candidates.size(); ++i) {
        Candidate& c = work.candidates[i];
        if (!c.valid) continue;
        c.next = work.head[c.voxel];
        work.head[c.voxel] = static_cast<std::int32_t>(i);
    }
}

}  // namespace

void place_candidates(const Scene& scene,
                      const core::SE3& T_world_vehicle,
                      const FrameBoxes& boxes,
                      const core::OccupancyGrid& grid,
                      Workspace& work) {
    const std::vector<FrameBox>& frame_boxes = *boxes.boxes;
    const std::vector<std::size_t> tile_list = overlapping_tiles(scene, T_world_vehicle);
    const std::vector<Tile>& tiles = scene.world.tiles;
    const std::vector<MovingTrack>& moving = scene.tracks.moving;
    // Each tile and each box writes its own range of the candidates.
    std::vector<std::size_t> offsets(tile_list.size() + frame_boxes.size() + 1, 0);
    for (std::size_t i = 0; i < tile_list.size(); ++i)
        offsets[i + 1] = offsets[i] + tiles[tile_list[i]].end - tiles[tile_list[i]].begin;
    for (std::size_t b = 0; b < frame_boxes.size(); ++b) {
        const std::size_t i = tile_list.size() + b;
        offsets[i + 1] = offsets[i] + moving[frame_boxes[b].map - 1].surfels.size();
    }
    work.candidates.resize(offsets.back());
    // World cells are relative to the origin: p_vehicle = R_vw * p_rel + t_vw_rel.
    const core::SE3 T_vehicle_world = T_world_vehicle.inverse();
    const Eigen::Matrix3f R_vw = T_vehicle_world.rotation().cast<float>();
    const Eigen::Vector3f t_vw_rel = (T_vehicle_world * scene.origin).cast<float>();
    parallel::parallel_for_all(tile_list.size() + frame_boxes.size(), [&](std::size_t i) {
        Candidate* out = work.candidates.data() + offsets[i];
        if (i < tile_list.size()) {
            const Tile& tile = tiles[tile_list[i]];
            for (std::size_t j = tile.begin; j < tile.end; ++j, ++out) {
                const Surfel& s = scene.world.surfels[j];
                place(s, R_vw, R_vw * s.mean + t_vw_rel, 0, grid, *out);
            }
        } else {
            const std::size_t b = i - tile_list.size();
            const core::SE3 T_vehicle_box = frame_boxes[b].box.pose();
            const Eigen::Matrix3f R = T_vehicle_box.rotation().cast<float>();
            const Eigen::Vector3f t = T_vehicle_box.translation().cast<float>();
            for (const Surfel& s : moving[frame_boxes[b].map - 1].surfels) {
                place(s, R, R * s.mean + t, static_cast<std::uint32_t>(b + 1), grid, *out);
                ++out;
            }
        }
    });
    link_voxels(grid.num_voxels(), work);
}

void find_static_surfaces(std::size_t voxels, Workspace& work) {
    const std::vector<Candidate>& candidates = work.candidates;
    StaticSurfaces& surfaces = work.surfaces;
    surfaces.mean.resize(voxels);
    surfaces.present.assign(voxels, 0);
    parallel::parallel_ranges(voxels, 4096, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            std::uint32_t hits = 0;
            for (std::int32_t i = work.head[v]; i >= 0;
                 i = candidates[static_cast<std::size_t>(i)].next) {
                const Candidate& c = candidates[static_cast<std::size_t>(i)];
                if (c.box != 0) continue;
                sum += static_cast<float>(c.hits) * c.mean;
                hits += c.hits;
            }
            if (hits == 0) continue;
            surfaces.mean[v] = sum / static_cast<float>(hits);
            surfaces.present[v] = 1;
        }
    });
}

}  // namespace zopp::occupancy::detail
