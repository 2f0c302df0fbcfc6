// SPDX-License-Identifier: MIT
// 4D occupancy and flow from the reconstructed scene (paper section 3.4), without a neural
// reconstruction: the static background is fused over every frame in the world frame, each
// moving object over its track in its own box frame, and the result is decoded per frame into
// the Occ3D layout (semantics, LiDAR and camera visibility, flow) in that frame's vehicle frame.
//
// The fused scene is a sparse map of surfels: a hash of small world cells (world_voxel_m, half
// an output voxel by default), each holding the mean of the points that fell into it, the mean
// direction back to the sensors, a hit count and class votes. Nothing is allocated where no
// point fell, so the world is never dense. The mean direction to the sensors is the outward side
// of the surface; the signed distance of an output voxel's centre to the surfels in it,
// (centre - mean) . outward, tells whether the centre lies inside the solid (how Occ3D and the
// synthetic truth decide a voxel), so a surface through a voxel marks the voxel on its solid
// side. That keeps flat structure (road, a wall) one voxel thick and in place, and thin
// structure (poles, signs) survives because it is decided by the points it holds, not by an
// average over a volume. Free space comes from the frame's LiDAR rays: a fused static voxel that
// this frame's rays cross without ending in it is carved (ghosts of mislabelled moving objects).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/sequence.hpp"

namespace zopp::occupancy {

/// The stage's settings (config section "occupancy"). The grid defaults are Occ3D-Waymo's.
struct OccupancyConfig {
    double voxel_m = 0.4;  ///< output voxel edge
    double min_x_m = -40.0;
    double min_y_m = -40.0;
    double min_z_m = -1.0;
    double max_x_m = 40.0;
    double max_y_m = 40.0;
    double max_z_m = 5.4;
    /// Edge of the fused scene's cells (world frame and box frames); half an output voxel.
    double world_voxel_m = 0.2;
    /// A static output voxel needs this many fused LiDAR hits to be occupied (noise, stray
    /// ghosts); moving objects need 1 (they are seen in fewer frames).
    int min_hits = 2;
    /// A static voxel's class needs this many votes (labelled points); below it the voxel is
    /// occupied with class unknown (255).
    int min_class_votes = 2;
    /// Points within this distance of a moving box count as the object's (box edges, label
    /// bleeding), so they never smear the static background along the object's path.
    double box_margin_m = 0.15;
    /// Stuff-labelled points within this height above a moving box's bottom stay background.
    double ground_clearance_m = 0.2;
    /// A fused static voxel that at least this many of the frame's LiDAR rays cross, and in
    /// which none of them ends, is free in that frame (0 turns carving off).
    int carve_min_passes = 2;
    /// Camera visibility is traced with every n-th pixel in each direction (as the synthetic
    /// truth does) ...
    int camera_ray_stride_px = 2;
    /// ... but at most this many rays per camera (a larger stride for big images).
    int max_camera_rays = 16000;
    /// The hidden inside of vehicle boxes is filled (shrunk by this; negative: off).
    double box_fill_shrink_m = 0.25;
    /// Building facades are extended up through space the frame's LiDAR did not see.
    bool extend_buildings = true;
    /// Gaps in the observed ground are filled this many voxels out (0: off).
    int ground_fill_steps = 8;
    /// A grid whose per-frame working memory would exceed this is refused.
    double max_memory_mb = 2048.0;
};

/// Bytes one decoded frame needs: the grid itself and the decoder's per-voxel work arrays.
[[nodiscard]] double decode_memory_bytes(const core::GridSpec& spec);

/// Throws std::invalid_argument naming the setting if the config is unusable: a non-positive
/// voxel, an empty extent, a grid over max_memory_mb.
void validate(const OccupancyConfig& config);

/// What the reconstruction counted (run.json counts).
struct ReconstructionStats {
    std::size_t frames_integrated = 0;
    std::size_t static_points = 0;
    std::size_t object_points = 0;
    std::size_t dropped_points = 0;  ///< labelled as a moving object but outside its box
    std::size_t static_surfels = 0;
    std::size_t object_surfels = 0;
    std::size_t dynamic_tracks = 0;
};

/// Seconds per named decode step, summed over the decodes it is given to (for the benchmark:
/// bench/occupancy_bench prints one counter per step). Steps keep their first-seen order.
struct DecodeProfile {
    std::vector<std::pair<std::string, double>> seconds;
    void add(std::string_view step, double s);
};

/// The scene over a sequence. Use: integrate() every frame (any order), finalize() once, then
/// decode() any frame. Frames are processed one at a time, so the caller can stream them from
/// disk; memory is the fused scene, not the sequence.
class SceneReconstruction {
  public:
    /// poses: one per frame; tracks: boxes in the vehicle frame of their frames (boxes.json).
    /// Throws std::invalid_argument on a bad config (see validate) or more than 65535 moving
    /// tracks.
    SceneReconstruction(const OccupancyConfig& config,
                        const core::SequenceInfo& info,
                        const std::vector<core::FramePose>& poses,
                        const std::vector<core::Track>& tracks);
    ~SceneReconstruction();
    SceneReconstruction(const SceneReconstruction&) = delete;
    SceneReconstruction& operator=(const SceneReconstruction&) = delete;

    /// Adds one frame: clouds in the vehicle frame in SequenceInfo::lidars order, labels for
    /// their points concatenated in that order. Throws std::invalid_argument if the label count
    /// differs from the point count or frame is out of range.
    void integrate(std::size_t frame,
                   std::span<const core::PointCloud> clouds,
                   std::span<const core::PointLabel> labels);

    /// Freezes the fused scene (call once, after the last integrate).
    void finalize();

    /// The frame's grid in its vehicle frame. clouds: the frame's LiDAR (for its visibility
    /// mask and free space). Requires finalize(). Reuses work arrays: one decode at a time.
    [[nodiscard]] core::OccupancyGrid decode(std::size_t frame,
                                             std::span<const core::PointCloud> clouds) const;
    /// The same, adding each step's time to profile.
    [[nodiscard]] core::OccupancyGrid decode(std::size_t frame,
                                             std::span<const core::PointCloud> clouds,
                                             DecodeProfile& profile) const;

    [[nodiscard]] const ReconstructionStats& stats() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Classes decided as ground (a voxel through which the surface passes, and all below it, as in
/// Occ3D and the synthetic truth), as thin (occupied wherever it has points: thinner than a
/// voxel, so the centre test would lose it), or else as solids (the centre test).
[[nodiscard]] bool is_ground_class(core::ClassId id);
[[nodiscard]] bool is_thin_class(core::ClassId id);

}  // namespace zopp::occupancy
