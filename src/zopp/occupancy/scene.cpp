// SPDX-License-Identifier: MIT
// SceneReconstruction: the fused scene's life cycle (integrate every frame, finalize, decode any
// frame) over the steps of fusion.cpp and decode.cpp.
#include <stdexcept>
#include <string>

#include "zopp/occupancy/decode.hpp"
#include "zopp/occupancy/fusion.hpp"
#include "zopp/occupancy/occupancy.hpp"

namespace zopp::occupancy {
namespace detail {

Scene make_scene(const OccupancyConfig& config,
                 const core::SequenceInfo& info,
                 const std::vector<core::FramePose>& poses,
                 const std::vector<core::Track>& tracks) {
    validate(config);
    Scene s;
    s.config = config;
    s.spec = core::grid_spec_of(config);
    s.info = info;
    s.poses = poses;
    if (!poses.empty()) s.origin = poses.front().T_world_vehicle.translation();
    s.tracks = lay_out_tracks(poses, tracks);
    s.cameras =
        camera_rays(info.cameras, config.camera_ray_stride_px, config.max_camera_rays, s.spec);
    return s;
}

FusionFrame fusion_frame(const Scene& s, std::size_t frame) {
    const core::SE3& T_world_vehicle = s.poses[frame].T_world_vehicle;
    return {T_world_vehicle,
            T_world_vehicle.translation() - s.origin,
            &s.tracks.boxes_by_frame[frame],
            s.tracks.moving_ids,
            s.config.world_voxel_m,
            s.config.box_margin_m,
            s.config.ground_clearance_m};
}

}  // namespace detail

struct SceneReconstruction::Impl {
    detail::Scene scene;
    detail::Fusion fusion;
    detail::WorldSurfels world;
    ReconstructionStats stats;
    bool finalized = false;
    /// decode() reuses these: it is therefore not to be called from two threads at once.
    mutable detail::Workspace work;

    // The frame and cloud count checks that integrate and decode share.
    void check_frame(std::size_t frame, std::span<const core::PointCloud> clouds) const {
        if (frame >= scene.poses.size())
            throw std::invalid_argument("frame " + std::to_string(frame) + " beyond the sequence");
        if (clouds.size() != scene.info.lidars.size())
            throw std::invalid_argument("expected " + std::to_string(scene.info.lidars.size()) +
                                        " LiDAR clouds, got " + std::to_string(clouds.size()));
    }

    core::OccupancyGrid decode(std::size_t frame,
                               std::span<const core::PointCloud> clouds,
                               DecodeProfile* profile) const {
        if (!finalized) throw std::logic_error("decode before finalize");
        check_frame(frame, clouds);
        const auto tiles = detail::tile_spans(
            world,
            detail::grid_tiles(scene.spec, scene.origin, scene.poses[frame].T_world_vehicle));
        return detail::decode_frame(scene, tiles, frame, clouds, work, profile);
    }
};

SceneReconstruction::SceneReconstruction(const OccupancyConfig& config,
                                         const core::SequenceInfo& info,
                                         const std::vector<core::FramePose>& poses,
                                         const std::vector<core::Track>& tracks)
    : impl_(std::make_unique<Impl>()) {
    impl_->scene = detail::make_scene(config, info, poses, tracks);
    impl_->stats.dynamic_tracks = impl_->scene.tracks.moving.size();
}

SceneReconstruction::~SceneReconstruction() = default;

void SceneReconstruction::integrate(std::size_t frame,
                                    std::span<const core::PointCloud> clouds,
                                    std::span<const core::PointLabel> labels) {
    Impl& m = *impl_;
    if (m.finalized) throw std::logic_error("integrate after finalize");
    m.check_frame(frame, clouds);
    std::size_t total = 0;
    for (const core::PointCloud& cloud : clouds)
        total += cloud.size();
    if (labels.size() != total)
        throw std::invalid_argument(std::to_string(labels.size()) + " labels for " +
                                    std::to_string(total) + " points");
    const detail::PointCounts counts = detail::fuse_frame(
        detail::fusion_frame(m.scene, frame), m.scene.info.lidars, clouds, labels, m.fusion);
    m.stats.static_points += counts.static_points;
    m.stats.object_points += counts.object_points;
    m.stats.dropped_points += counts.dropped_points;
    ++m.stats.frames_integrated;
}

void SceneReconstruction::finalize() {
    Impl& m = *impl_;
    if (m.finalized) throw std::logic_error("finalize called twice");
    m.finalized = true;
    detail::Scene& s = m.scene;
    m.world = detail::finalize_fusion(m.fusion, s.tracks.moving, s.config.world_voxel_m);
    for (const detail::MovingTrack& track : s.tracks.moving)
        m.stats.object_surfels += track.surfels.size();
    m.stats.static_surfels = m.world.surfels.size();
}

core::OccupancyGrid SceneReconstruction::decode(std::size_t frame,
                                                std::span<const core::PointCloud> clouds) const {
    return impl_->decode(frame, clouds, nullptr);
}

core::OccupancyGrid SceneReconstruction::decode(std::size_t frame,
                                                std::span<const core::PointCloud> clouds,
                                                DecodeProfile& profile) const {
    return impl_->decode(frame, clouds, &profile);
}

const ReconstructionStats& SceneReconstruction::stats() const {
    return impl_->stats;
}

}  // namespace zopp::occupancy
