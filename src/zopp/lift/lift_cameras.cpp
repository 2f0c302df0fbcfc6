// SPDX-License-Identifier: MIT
#include "zopp/lift/lift_cameras.hpp"

#include <algorithm>
#include <limits>

#include <tbb/parallel_for.h>

namespace zopp::lift {
namespace {

// The class a thing mask gives a pixel: its track's, except on the vehicle part of a rider's
// track. A cyclist is one track (rider and bicycle, as Waymo labels them) whose points are
// bicyclist on the rider and bicycle on the bicycle; the semantic mask tells them apart.
core::ClassId thing_class(core::ClassId track_class, std::uint8_t semantic) {
    if (track_class == core::ClassId::kBicyclist &&
        semantic == static_cast<std::uint8_t>(core::ClassId::kBicycle)) {
        return core::ClassId::kBicycle;
    }
    if (track_class == core::ClassId::kMotorcyclist &&
        semantic == static_cast<std::uint8_t>(core::ClassId::kMotorcycle)) {
        return core::ClassId::kMotorcycle;
    }
    return track_class;
}

// Projection of every (finite) point into one camera, in chunks so that the parallel loop's
// output order is the point order whatever the scheduling.
constexpr std::size_t kChunkPoints = 16384;

void project_camera(std::span<const core::PointXYZI> points,
                    const CameraProjector& projector,
                    std::span<const std::uint8_t> skip,
                    LiftWorkspace::Buffers::Camera& cam) {
    const std::size_t n = points.size();
    const std::size_t num_chunks = (n + kChunkPoints - 1) / kChunkPoints;
    if (cam.chunks.size() < num_chunks) cam.chunks.resize(num_chunks);
    tbb::parallel_for(std::size_t{0}, num_chunks, [&](std::size_t c) {
        cam.chunks[c].clear();
        projector.project(points, skip, c * kChunkPoints, std::min(n, (c + 1) * kChunkPoints),
                          cam.chunks[c]);
    });
    cam.projected.clear();
    for (std::size_t c = 0; c < num_chunks; ++c)
        cam.projected.insert(cam.projected.end(), cam.chunks[c].begin(), cam.chunks[c].end());
}

// Algorithm 1 for one camera: masks near to far (by the median depth of their points), each
// through filter_mask_parallax.
void filter_camera(const LiftCamera& camera,
                   const ParallaxFilterConfig& config,
                   LiftWorkspace::Buffers::Camera& cam) {
    const std::size_t num_tracks = camera.tracks.size();
    bucket_by_key(cam.track, num_tracks, cam.mask_start, cam.by_mask);
    cam.mask_order.clear();
    for (std::size_t t = 0; t < num_tracks; ++t) {
        const std::uint32_t begin = cam.mask_start[t];
        const std::uint32_t end = cam.mask_start[t + 1];
        if (end - begin < 2) continue;
        cam.depths.clear();
        for (std::uint32_t s = begin; s < end; ++s)
            cam.depths.push_back(cam.projected[cam.by_mask[s]].depth_m);
        const auto middle = cam.depths.begin() + (end - begin) / 2;
        std::nth_element(cam.depths.begin(), middle, cam.depths.end());
        cam.mask_order.emplace_back(*middle, static_cast<std::uint32_t>(t));
    }
    std::sort(cam.mask_order.begin(), cam.mask_order.end());  // near to far; ties by track
    const int width = camera.sensor->model.width_px();
    const int height = camera.sensor->model.height_px();
    for (const auto& [depth, t] : cam.mask_order) {
        const std::uint32_t begin = cam.mask_start[t];
        const std::uint32_t end = cam.mask_start[t + 1];
        cam.mask_points.clear();
        for (std::uint32_t s = begin; s < end; ++s) {
            const ProjectedPoint& p = cam.projected[cam.by_mask[s]];
            cam.mask_points.push_back({p.u_px, p.v_px, p.depth_m});
        }
        cam.mask_removed.assign(cam.mask_points.size(), 0U);
        const ParallaxFilterStats stats = filter_mask_parallax(
            cam.mask_points, width, height, config, cam.mask_removed, cam.parallax);
        cam.stats.windows_split += stats.windows_split;
        cam.stats.rect_many_near += stats.rect_many_near;
        cam.stats.rect_single_near += stats.rect_single_near;
        cam.stats.points_removed += stats.points_removed;
        for (std::uint32_t s = begin; s < end; ++s)
            if (cam.mask_removed[s - begin] != 0) cam.removed[cam.by_mask[s]] = 1;
    }
}

}  // namespace

// Per camera (in parallel): projection, the mask under each point, Algorithm 1.
void label_cameras(std::span<const core::PointXYZI> points,
                   std::span<const LiftCamera> cameras,
                   const LiftConfig& config,
                   LiftWorkspace::Buffers& ws) {
    ws.cameras.resize(cameras.size());
    ws.projectors.clear();
    for (const LiftCamera& camera : cameras)
        ws.projectors.emplace_back(*camera.sensor);
    tbb::parallel_for(std::size_t{0}, cameras.size(), [&](std::size_t c) {
        const LiftCamera& camera = cameras[c];
        LiftWorkspace::Buffers::Camera& cam = ws.cameras[c];
        cam.stats = {};
        project_camera(points, ws.projectors[c], ws.skip, cam);
        // Mask id -> index into the camera's tracks, a table up to the largest id (ids are
        // uint16), so that each point's lookup is one load.
        cam.id_track.assign(
            camera.tracks.empty() ? 1U : static_cast<std::size_t>(camera.tracks.back().id) + 1,
            kNone);
        for (std::size_t t = camera.tracks.size(); t > 0; --t)  // a repeated id: its first track
            cam.id_track[camera.tracks[t - 1].id] = static_cast<std::int32_t>(t - 1);
        const auto num_ids = static_cast<std::uint32_t>(cam.id_track.size());
        cam.track.resize(cam.projected.size());
        for (std::size_t i = 0; i < cam.projected.size(); ++i) {
            const std::uint16_t id = camera.instance[cam.projected[i].pixel];
            cam.track[i] = id != 0 && id < num_ids ? cam.id_track[id] : kNone;
        }
        cam.removed.assign(cam.projected.size(), 0U);
        if (config.parallax_filter) filter_camera(camera, config.parallax, cam);
        cam.track_instance.resize(camera.tracks.size());
        for (std::size_t t = 0; t < camera.tracks.size(); ++t) {
            const std::uint32_t gid = camera.tracks[t].global_id;
            cam.track_instance[t] =
                gid == 0 ? kNone
                         : static_cast<std::int32_t>(std::lower_bound(ws.instance_ids.begin(),
                                                                      ws.instance_ids.end(), gid) -
                                                     ws.instance_ids.begin());
        }
    });
}

// Combine the cameras, in camera order: a thing label beats a stuff label; between thing labels
// the higher track score wins, then the earlier camera; the stuff label is the first camera's
// that sees the point outside every thing mask. A camera whose filter removed the point from a
// mask gives it no label at all (its semantic mask shows the thing there too).
void combine_cameras(std::size_t n,
                     std::span<const LiftCamera> cameras,
                     LiftCounts& counts,
                     LiftWorkspace::Buffers& ws) {
    ws.seen.assign(n, 0U);
    ws.parallax_removed.assign(n, 0U);
    ws.instance.assign(n, kNone);
    ws.instance_score.assign(n, -std::numeric_limits<float>::infinity());
    ws.instance_class.assign(n, 0U);
    ws.stuff_class.assign(n, 0U);
    for (std::size_t c = 0; c < cameras.size(); ++c) {
        const LiftCamera& camera = cameras[c];
        LiftWorkspace::Buffers::Camera& cam = ws.cameras[c];
        counts.parallax.windows_split += cam.stats.windows_split;
        counts.parallax.rect_many_near += cam.stats.rect_many_near;
        counts.parallax.rect_single_near += cam.stats.rect_single_near;
        counts.parallax.points_removed += cam.stats.points_removed;
        for (std::size_t i = 0; i < cam.projected.size(); ++i) {
            const ProjectedPoint& p = cam.projected[i];
            const std::uint32_t point = p.point;
            ws.seen[point] = 1;
            if (cam.removed[i] != 0) {
                ws.parallax_removed[point] = 1;
                continue;
            }
            // The semantic pixel is read only where it decides something (a cache miss each).
            auto semantic = [&]() -> std::uint8_t {
                return camera.semantic.empty() ? std::uint8_t{0} : camera.semantic[p.pixel];
            };
            const std::int32_t t = cam.track[i];
            if (t == kNone) {
                if (ws.stuff_class[point] == 0) ws.stuff_class[point] = semantic();
                continue;
            }
            const core::MaskTrack& track = camera.tracks[static_cast<std::size_t>(t)];
            const bool rider = track.class_id == core::ClassId::kBicyclist ||
                               track.class_id == core::ClassId::kMotorcyclist;
            const auto cls = static_cast<std::uint8_t>(
                rider ? thing_class(track.class_id, semantic()) : track.class_id);
            const std::int32_t instance = cam.track_instance[static_cast<std::size_t>(t)];
            if (instance == kNone) {
                // A thing mask without a global id: its class, but no instance.
                if (ws.stuff_class[point] == 0) ws.stuff_class[point] = cls;
                continue;
            }
            const auto score = static_cast<float>(track.score);
            if (score > ws.instance_score[point]) {
                ws.instance_score[point] = score;
                ws.instance[point] = instance;
                ws.instance_class[point] = cls;
            }
        }
    }
}

}  // namespace zopp::lift
