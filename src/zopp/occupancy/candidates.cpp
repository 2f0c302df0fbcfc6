// SPDX-License-Identifier: MIT
// Decode steps 1-3: the candidates of the frame, their per-voxel lists, the static surfaces.
#include <algorithm>
#include <cmath>
#include <utility>

#include "zopp/occupancy/decode.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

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
                      std::span<const std::span<const Surfel>> tile_list,
                      const core::SE3& T_world_vehicle,
                      const FrameBoxes& boxes,
                      const core::OccupancyGrid& grid,
                      Workspace& work) {
    const std::vector<FrameBox>& frame_boxes = *boxes.boxes;
    const std::vector<MovingTrack>& moving = scene.tracks.moving;
    // Each tile and each box writes its own range of the candidates.
    std::vector<std::size_t> offsets(tile_list.size() + frame_boxes.size() + 1, 0);
    for (std::size_t i = 0; i < tile_list.size(); ++i)
        offsets[i + 1] = offsets[i] + tile_list[i].size();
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
            for (const Surfel& s : tile_list[i]) {
                place(s, R_vw, R_vw * s.mean + t_vw_rel, 0, grid, *out);
                ++out;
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
