// SPDX-License-Identifier: MIT
// SceneReconstruction: the fused scene's life cycle (integrate every frame, finalize, decode any
// frame) over the steps of fusion.cpp and decode.cpp.
#include <stdexcept>
#include <string>

#include "zopp/occupancy/decode.hpp"
#include "zopp/occupancy/fusion.hpp"
#include "zopp/occupancy/occupancy.hpp"

namespace zopp::occupancy {

struct SceneReconstruction::Impl {
    detail::Scene scene;
    detail::Fusion fusion;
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
};

SceneReconstruction::SceneReconstruction(const OccupancyConfig& config,
                                         const core::SequenceInfo& info,
                                         const std::vector<core::FramePose>& poses,
                                         const std::vector<core::Track>& tracks)
    : impl_(std::make_unique<Impl>()) {
    validate(config);
    detail::Scene& s = impl_->scene;
    s.config = config;
    s.spec = core::grid_spec_of(config);
    s.info = info;
    s.poses = poses;
    if (!poses.empty()) s.origin = poses.front().T_world_vehicle.translation();
    s.tracks = detail::lay_out_tracks(poses, tracks);
    impl_->stats.dynamic_tracks = s.tracks.moving.size();
    s.cameras = detail::camera_rays(info.cameras, config.camera_ray_stride_px,
                                    config.max_camera_rays, s.spec);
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
    const detail::Scene& s = m.scene;
    const core::SE3& T_world_vehicle = s.poses[frame].T_world_vehicle;
    const detail::FusionFrame fusion_frame{T_world_vehicle,
                                           T_world_vehicle.translation() - s.origin,
                                           &s.tracks.boxes_by_frame[frame],
                                           s.tracks.moving_ids,
                                           s.config.world_voxel_m,
                                           s.config.box_margin_m,
                                           s.config.ground_clearance_m};
    const detail::PointCounts counts =
        detail::fuse_frame(fusion_frame, s.info.lidars, clouds, labels, m.fusion);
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
    s.world = detail::finalize_fusion(m.fusion, s.tracks.moving, s.config.world_voxel_m);
    for (const detail::MovingTrack& track : s.tracks.moving)
        m.stats.object_surfels += track.surfels.size();
    m.stats.static_surfels = s.world.surfels.size();
}

core::OccupancyGrid SceneReconstruction::decode(std::size_t frame,
                                                std::span<const core::PointCloud> clouds) const {
    if (!impl_->finalized) throw std::logic_error("decode before finalize");
    impl_->check_frame(frame, clouds);
    return detail::decode_frame(impl_->scene, frame, clouds, impl_->work, nullptr);
}

core::OccupancyGrid SceneReconstruction::decode(std::size_t frame,
                                                std::span<const core::PointCloud> clouds,
                                                DecodeProfile& profile) const {
    if (!impl_->finalized) throw std::logic_error("decode before finalize");
    impl_->check_frame(frame, clouds);
    return detail::decode_frame(impl_->scene, frame, clouds, impl_->work, &profile);
}

const ReconstructionStats& SceneReconstruction::stats() const {
    return impl_->stats;
}

}  // namespace zopp::occupancy
