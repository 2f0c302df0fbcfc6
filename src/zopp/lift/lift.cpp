// SPDX-License-Identifier: MIT
#include "zopp/lift/lift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "zopp/lift/class_extent.hpp"
#include "zopp/lift/neighbourhood.hpp"
#include "zopp/lift/size_filter.hpp"

namespace zopp::lift {
namespace {

constexpr std::int32_t kNone = -1;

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

}  // namespace

struct LiftWorkspace::Buffers {
    // Per camera.
    struct Camera {
        std::vector<std::vector<ProjectedPoint>> chunks;
        std::vector<ProjectedPoint> projected;
        std::vector<std::int32_t> id_track;     // mask id -> index into tracks, or kNone
        std::vector<std::int32_t> track;        // per projected point: index into tracks, or kNone
        std::vector<std::uint8_t> removed;      // per projected point: removed by the filter
        std::vector<std::uint32_t> mask_start;  // counting sort of projected points by track
        std::vector<std::uint32_t> by_mask;
        std::vector<std::pair<float, std::uint32_t>> mask_order;  // (median depth, track)
        std::vector<float> depths;
        std::vector<MaskPoint> mask_points;
        std::vector<std::uint8_t> mask_removed;
        std::vector<std::int32_t> track_instance;  // per track: dense instance index or kNone
        ParallaxWorkspace parallax;
        ParallaxFilterStats stats;
    };
    std::vector<Camera> cameras;
    std::vector<CameraProjector> projectors;
    // Per point.
    std::vector<std::uint8_t> skip;
    std::vector<std::uint8_t> seen;
    std::vector<std::uint8_t> parallax_removed;
    std::vector<std::int32_t> instance;  // dense instance index of the best thing label
    std::vector<float> instance_score;
    std::vector<std::uint8_t> instance_class;
    std::vector<std::uint8_t> stuff_class;
    // Instances.
    std::vector<std::uint32_t> instance_ids;  // dense index -> global id
    std::vector<std::uint32_t> instance_start;
    std::vector<std::uint32_t> instance_points;
    std::vector<std::uint8_t> dbscan_removed;  // 1: DBSCAN noise (or not the largest), 2: size,
                                               // 3: depth gap
    std::vector<std::uint8_t> ground_exclude;
    std::vector<std::uint8_t> has_points;  // per instance: some point keeps its label
    struct Cluster {
        std::vector<Eigen::Vector3f> xyz;
        std::vector<std::uint32_t> sizes;
        KDistanceWorkspace knn;
        std::vector<std::uint8_t> rejected;  // per cluster: 1 size filter, 2 depth-gap filter
        std::vector<std::uint8_t> behind;    // the size filter's verdicts before the depth gap
        SizeFilterWorkspace size;
        DbscanResult result;
        DbscanWorkspace workspace;
    };
    tbb::enumerable_thread_specific<Cluster> cluster;
};

LiftWorkspace::LiftWorkspace() : buffers_(new Buffers) {}
LiftWorkspace::~LiftWorkspace() {
    delete buffers_;
}

namespace {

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

// Counting sort of indices by key: members[start[k] .. start[k + 1]) are the indices i, in
// ascending order, with keys[i] == k; indices whose key is kNone are left out.
void bucket_by_key(std::span<const std::int32_t> keys,
                   std::size_t num_keys,
                   std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& members) {
    start.assign(num_keys + 1, 0U);
    for (const std::int32_t k : keys)
        if (k != kNone) ++start[static_cast<std::size_t>(k) + 1];
    for (std::size_t k = 0; k < num_keys; ++k)
        start[k + 1] += start[k];
    members.resize(start[num_keys]);
    std::vector<std::uint32_t>& cursor = start;  // shifted by the scatter, restored below
    for (std::size_t i = 0; i < keys.size(); ++i)
        if (keys[i] != kNone)
            members[cursor[static_cast<std::size_t>(keys[i])]++] = static_cast<std::uint32_t>(i);
    for (std::size_t k = num_keys; k > 0; --k)
        cursor[k] = cursor[k - 1];
    cursor[0] = 0;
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

// Instance points less than the clearance above the ground lose their instance label (they fall
// back to their stuff label). The ground model sees only the points outside every instance, so
// that a car's lowest returns are not taken for the road. Returns the number removed.
std::size_t remove_ground(std::span<const core::PointXYZI> points,
                          const LiftConfig& config,
                          LiftWorkspace::Buffers& ws) {
    const std::size_t n = points.size();
    ws.ground_exclude.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        ws.ground_exclude[i] = ws.instance[i] != kNone || ws.skip[i] != 0 ? 1 : 0;
    const ground::GroundModel model =
        ground::build_ground_model(points, config.ground, ws.ground_exclude);
    if (model.empty()) return 0;
    std::size_t removed = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (ws.instance[i] == kNone) continue;
        const core::PointXYZI& p = points[i];
        if (model.height_above_ground_m(p.x, p.y, p.z) < config.ground_clearance_m) {
            ws.instance[i] = kNone;
            ++removed;
        }
    }
    return removed;
}

// The samples the k-distance of an instance is read from (neighbourhood.hpp): 256 keep the
// median's sampling error near 3 % (1 / sqrt(256) / 2) at 256 x n distance evaluations.
constexpr std::size_t kKnnSamples = 256;

// DBSCAN of one instance's points (slots [begin, end) of ws.instance_points), then the size
// filter of its clusters (size_filter.hpp, seen from `viewpoint`); marks the points they drop in
// ws.dbscan_removed (1: DBSCAN, 2: the size filter).
void dbscan_instance(std::span<const core::PointXYZI> points,
                     const LiftConfig& config,
                     const Eigen::Vector3f& viewpoint,
                     std::uint32_t begin,
                     std::uint32_t end,
                     LiftWorkspace::Buffers& ws) {
    LiftWorkspace::Buffers::Cluster& cl = ws.cluster.local();
    cl.xyz.clear();
    double range_sum_m = 0.0;
    for (std::uint32_t s = begin; s < end; ++s) {
        const core::PointXYZI& p = points[ws.instance_points[s]];
        cl.xyz.emplace_back(p.x, p.y, p.z);
        range_sum_m += std::sqrt(static_cast<double>(p.x) * p.x +
                                 static_cast<double>(p.y) * p.y);  // hypot is slow
    }
    DbscanConfig dbscan_config = config.dbscan;
    const double spacing_m =
        config.dbscan_eps_spacing > 0.0
            ? k_distance_quantile_m(cl.xyz, config.dbscan.min_points - 1,
                                    config.dbscan_eps_quantile, kKnnSamples, cl.knn)
            : 0.0;
    dbscan_config.eps_m =
        std::max({dbscan_config.eps_m, config.dbscan_eps_spacing * spacing_m,
                  config.dbscan_eps_per_m * range_sum_m / static_cast<double>(end - begin)});
    dbscan(cl.xyz, dbscan_config, cl.result, cl.workspace);
    cl.rejected.assign(static_cast<std::size_t>(cl.result.num_clusters), 0U);
    const ClassExtent extent =
        max_class_extent(static_cast<core::ClassId>(ws.instance_class[ws.instance_points[begin]]));
    if (config.size_filter) {
        (void)reject_oversized_clusters(cl.xyz, cl.result.labels, cl.result.num_clusters, viewpoint,
                                        extent, config.size_margin, cl.rejected, cl.size);
    }
    if (config.depth_gap_filter) {  // marks 2 in `rejected`: its points count as behind_removed
        cl.behind.assign(cl.rejected.begin(), cl.rejected.end());
        (void)reject_clusters_behind(cl.xyz, cl.result.labels, cl.result.num_clusters, viewpoint,
                                     extent, cl.rejected, cl.size);
        for (std::size_t c = 0; c < cl.rejected.size(); ++c)
            if (cl.rejected[c] != 0 && cl.behind[c] == 0) cl.rejected[c] = 2;
    }
    std::int32_t keep = kNone;  // kNone with kAll: every cluster
    if (config.dbscan_keep == ClusterKeep::kLargest) {
        cl.sizes.assign(static_cast<std::size_t>(cl.result.num_clusters), 0U);
        for (const std::int32_t label : cl.result.labels)
            if (label >= 0) ++cl.sizes[static_cast<std::size_t>(label)];
        std::uint32_t best = 0;
        for (std::size_t label = 0; label < cl.sizes.size(); ++label) {
            if (cl.rejected[label] == 0 && cl.sizes[label] > best) {
                best = cl.sizes[label];
                keep = static_cast<std::int32_t>(label);
            }
        }
    }
    for (std::uint32_t s = begin; s < end; ++s) {
        const std::int32_t label = cl.result.labels[s - begin];
        const bool kept = label >= 0 && (keep == kNone || label == keep);
        if (!kept) {
            ws.dbscan_removed[ws.instance_points[s]] = 1;
        } else if (const std::uint8_t r = cl.rejected[static_cast<std::size_t>(label)]; r != 0) {
            ws.dbscan_removed[ws.instance_points[s]] = r == 2 ? 3 : 2;
        }
    }
}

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

// The ground under the masks, then DBSCAN and the size filter per instance, over the points of
// all cameras with that global id.
void filter_instances(std::span<const core::PointXYZI> points,
                      std::span<const LiftCamera> cameras,
                      const LiftConfig& config,
                      LiftCounts& counts,
                      LiftWorkspace::Buffers& ws) {
    if (config.ground_filter) counts.ground_removed = remove_ground(points, config, ws);
    const std::size_t num_instances = ws.instance_ids.size();
    bucket_by_key(ws.instance, num_instances, ws.instance_start, ws.instance_points);
    ws.dbscan_removed.assign(points.size(), 0U);
    if (!config.dbscan_filter) return;
    // The size filter's viewpoint: the cameras' mean centre (they sit within a metre or two of
    // each other on the roof; the masks are what the cameras see).
    Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
    for (const LiftCamera& camera : cameras)
        viewpoint += camera.sensor->T_vehicle_camera.translation().cast<float>();
    if (!cameras.empty()) viewpoint /= static_cast<float>(cameras.size());
    tbb::parallel_for(std::size_t{0}, num_instances, [&](std::size_t k) {
        const std::uint32_t begin = ws.instance_start[k];
        const std::uint32_t end = ws.instance_start[k + 1];
        if (begin == end) return;
        // An instance with fewer points than a DBSCAN core needs would be all noise: a far
        // cyclist's 4 returns are the cyclist, so they are kept (nothing to tell apart).
        if (config.dbscan_keep_small && end - begin < config.dbscan.min_points) return;
        dbscan_instance(points, config, viewpoint, begin, end, ws);
    });
}

// The labels and the counts from the combined and filtered per-point state.
void write_labels(std::size_t n, LiftResult& result, LiftWorkspace::Buffers& ws) {
    LiftCounts& counts = result.counts;
    ws.has_points.assign(ws.instance_ids.size(), 0U);
    for (std::size_t i = 0; i < n; ++i) {
        counts.in_view += ws.seen[i];
        counts.parallax_removed += ws.parallax_removed[i];
        core::PointLabel& label = result.labels[i];
        if (ws.instance[i] != kNone && ws.dbscan_removed[i] == 0) {
            label.class_id = ws.instance_class[i];
            label.instance_id = ws.instance_ids[static_cast<std::size_t>(ws.instance[i])];
            ws.has_points[static_cast<std::size_t>(ws.instance[i])] = 1;
            ++counts.thing_points;
        } else {
            counts.dbscan_removed += ws.dbscan_removed[i] == 1 ? 1U : 0U;
            counts.size_removed += ws.dbscan_removed[i] == 2 ? 1U : 0U;
            counts.behind_removed += ws.dbscan_removed[i] == 3 ? 1U : 0U;
            label.class_id = ws.stuff_class[i];
        }
        counts.labeled += label.class_id != 0 ? 1 : 0;
    }
    for (const std::uint8_t h : ws.has_points)
        counts.instances += h;
}

}  // namespace

void lift_points(std::span<const core::PointXYZI> points,
                 std::span<const LiftCamera> cameras,
                 const LiftConfig& config,
                 LiftResult& result,
                 LiftWorkspace& workspace) {
    LiftWorkspace::Buffers& ws = workspace.buffers();
    const std::size_t n = points.size();
    if (n > std::numeric_limits<std::uint32_t>::max()) {
        throw std::invalid_argument("lift: too many points in one frame");
    }
    for (const LiftCamera& camera : cameras) {
        const auto pixels = static_cast<std::size_t>(camera.sensor->model.width_px()) *
                            static_cast<std::size_t>(camera.sensor->model.height_px());
        if (camera.instance.size() != pixels ||
            (!camera.semantic.empty() && camera.semantic.size() != pixels)) {
            throw std::invalid_argument("lift: masks of camera " + camera.sensor->name +
                                        " do not match its calibrated size");
        }
    }
    LiftCounts& counts = result.counts;
    counts = {};
    counts.points = n;
    result.labels.assign(n, core::PointLabel{});

    // Points with NaN or infinite values take no part (and stay unlabeled).
    ws.skip.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const bool finite = core::first_non_finite(points.subspan(i, 1)) == 1;
        ws.skip[i] = finite ? 0 : 1;
        counts.non_finite += finite ? 0 : 1;
    }

    // Dense instance indices: the global ids of every camera's tracks, sorted.
    ws.instance_ids.clear();
    for (const LiftCamera& camera : cameras)
        for (const core::MaskTrack& track : camera.tracks)
            if (track.global_id != 0) ws.instance_ids.push_back(track.global_id);
    std::sort(ws.instance_ids.begin(), ws.instance_ids.end());
    ws.instance_ids.erase(std::unique(ws.instance_ids.begin(), ws.instance_ids.end()),
                          ws.instance_ids.end());

    label_cameras(points, cameras, config, ws);
    combine_cameras(n, cameras, counts, ws);
    filter_instances(points, cameras, config, counts, ws);
    write_labels(n, result, ws);
}

}  // namespace zopp::lift
