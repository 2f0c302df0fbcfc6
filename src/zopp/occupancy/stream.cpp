// SPDX-License-Identifier: MIT
#include "zopp/occupancy/stream.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include <tbb/parallel_pipeline.h>

#include "zopp/occupancy/decode.hpp"
#include "zopp/occupancy/world_stream.hpp"

namespace zopp::occupancy {
namespace {

using detail::Scene;

// Reads frame f and checks its cloud (and label) counts.
FrameInput read_checked(const Scene& scene,
                        const StreamCallbacks& io,
                        std::size_t f,
                        bool with_labels) {
    FrameInput in = io.read(f, with_labels);
    if (in.clouds.size() != scene.info.lidars.size())
        throw std::invalid_argument("expected " + std::to_string(scene.info.lidars.size()) +
                                    " LiDAR clouds, got " + std::to_string(in.clouds.size()));
    if (!with_labels) return in;
    std::size_t total = 0;
    for (const core::PointCloud& cloud : in.clouds)
        total += cloud.size();
    if (in.labels.size() != total)
        throw std::invalid_argument(std::to_string(in.labels.size()) + " labels for " +
                                    std::to_string(total) + " points");
    return in;
}

void report(const StreamCallbacks& io, int pass, std::size_t done) {
    if (io.progress) io.progress(pass, done);
}

// A frame on its way through a pass: its input and its points' records.
struct Token {
    FrameInput in;
    std::vector<detail::Record> records;
    detail::PointCounts counts;
};

// Frames in flight at once: one being applied, the next ones being read and recorded.
constexpr std::size_t kTokens = 3;

// Runs apply(frame, token) for every frame in order, the frames read (in order) and recorded
// (in parallel with other frames) ahead of it, at most kTokens at a time: the serial parts of
// one frame (reading, applying, decoding) overlap the parallel work of the next. Each step
// computes what the frame-by-frame loop did, so the outputs are the same.
template <typename Apply>
void pass_over_frames(const Scene& scene, const StreamCallbacks& io, const Apply& apply) {
    const std::size_t n = scene.poses.size();
    // Frames go through in order and at most kTokens are alive: frame f's token is free again
    // when frame f + kTokens is read.
    std::array<Token, kTokens> tokens;
    std::size_t next_read = 0;
    tbb::parallel_pipeline(
        kTokens,
        tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                            [&](tbb::flow_control& control) -> std::size_t {
                                                if (next_read == n) {
                                                    control.stop();
                                                    return 0;
                                                }
                                                tokens[next_read % kTokens].in =
                                                    read_checked(scene, io, next_read, true);
                                                return next_read++;
                                            }) &
            tbb::make_filter<std::size_t, std::size_t>(tbb::filter_mode::parallel,
                                                       [&](std::size_t f) {
                                                           Token& t = tokens[f % kTokens];
                                                           t.counts = detail::record_frame(
                                                               detail::fusion_frame(scene, f),
                                                               scene.info.lidars, t.in.clouds,
                                                               t.in.labels, t.records);
                                                           return f;
                                                       }) &
            tbb::make_filter<std::size_t, void>(
                tbb::filter_mode::serial_in_order,
                [&](std::size_t f) { apply(f, tokens[f % kTokens]); }));
}

// Pass 1: the moving objects fused into their maps, the world's cell tiles noted.
detail::TilePlan fuse_objects(Scene& scene,
                              const StreamCallbacks& io,
                              detail::Fusion& fusion,
                              ReconstructionStats& stats) {
    const std::size_t n = scene.poses.size();
    detail::TilePlanner planner;
    std::vector<detail::TileRect> rects(n);
    pass_over_frames(scene, io, [&](std::size_t f, const Token& t) {
        detail::apply_records(t.records, detail::MapsToFuse::kObjects, fusion);
        planner.note(f, t.records);
        stats.static_points += t.counts.static_points;
        stats.object_points += t.counts.object_points;
        stats.dropped_points += t.counts.dropped_points;
        ++stats.frames_integrated;
        rects[f] = detail::grid_tiles(scene.spec, scene.origin, scene.poses[f].T_world_vehicle);
        report(io, 1, f + 1);
    });
    // No world record was applied: this fills the objects' surfels only.
    (void)detail::finalize_fusion(fusion, scene.tracks.moving, scene.config.world_voxel_m);
    for (const detail::MovingTrack& track : scene.tracks.moving)
        stats.object_surfels += track.surfels.size();
    return planner.plan(std::move(rects), scene.config.world_voxel_m);
}

}  // namespace

StreamStats reconstruct_streamed(const OccupancyConfig& config,
                                 const core::SequenceInfo& info,
                                 const std::vector<core::FramePose>& poses,
                                 const std::vector<core::Track>& tracks,
                                 const StreamCallbacks& io) {
    Scene scene = detail::make_scene(config, info, poses, tracks);
    StreamStats out;
    out.reconstruction.dynamic_tracks = scene.tracks.moving.size();
    detail::Fusion fusion;
    const detail::TilePlan plan = fuse_objects(scene, io, fusion, out.reconstruction);
    // Pass 2: the world, and each frame's decode as soon as its tiles are complete.
    detail::StreamedWorld world(plan, config.world_voxel_m);
    detail::Workspace work;
    const std::size_t n = poses.size();
    std::size_t next = 0;  // the next frame to decode
    pass_over_frames(scene, io, [&](std::size_t g, const Token& t) {
        world.fuse(t.records);
        out.peak_live_cells = std::max(out.peak_live_cells, world.live_cells());
        world.complete(g, next);
        out.max_decode_lag = std::max(out.max_decode_lag, g - next);
        for (; next < n && plan.decodable_after[next] <= g; ++next) {
            const FrameInput decode_in =
                next == g ? FrameInput{} : read_checked(scene, io, next, false);
            const std::vector<core::PointCloud>& clouds =
                next == g ? t.in.clouds : decode_in.clouds;
            const auto tiles = world.tiles(plan.rects[next]);
            out.peak_live_surfels = std::max(out.peak_live_surfels, world.live_surfels());
            io.write(next, detail::decode_frame(scene, tiles, next, clouds, work, nullptr));
            world.free_after(next);
            report(io, 2, next + 1);
        }
    });
    out.reconstruction.static_surfels = world.completed_surfels();
    return out;
}

}  // namespace zopp::occupancy
