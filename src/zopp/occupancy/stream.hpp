// SPDX-License-Identifier: MIT
// The occupancy of a whole sequence with memory bounded by the street around the ego, not by
// the drive's length (issue 21). SceneReconstruction (occupancy.hpp) holds the fused world of
// the whole drive; this streams it, with the same outputs byte for byte:
//  1. a first pass over the frames fuses the moving objects (each in its box frame: they are
//     small, and a track can span the whole drive) and notes, per 8 m world tile, the last
//     frame whose points fall in it;
//  2. a second pass fuses the static world frame by frame, tile by tile. A tile whose last
//     frame has been fused becomes surfels; a frame is decoded as soon as every tile its grid
//     can draw on is complete, and a tile is freed once the last frame whose grid overlaps it
//     has been decoded.
// The live world is what lies within LiDAR range of the frames between a frame and its decode:
// flat in the drive's length (a drive that comes back to a place keeps what it saw there until
// then). The frames are read through callbacks, each twice for fusion and once for decoding.
// Each pass is a pipeline: up to three frames are read and their points recorded ahead of the
// one being applied (and decoded), so that serial work overlaps parallel work.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/occupancy_grid.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/occupancy/occupancy.hpp"

namespace zopp::occupancy {

/// One frame as the caller reads it: its clouds (vehicle frame, SequenceInfo::lidars order) and,
/// when asked for, its points' labels (concatenated in that order).
struct FrameInput {
    std::vector<core::PointCloud> clouds;
    std::vector<core::PointLabel> labels;
};

struct StreamCallbacks {
    /// Frame f's input; labels only when with_labels. May throw (the error propagates). Called
    /// from more than one thread, at most two calls at once (a frame read ahead while another
    /// is read for its decode): it must be safe to call concurrently.
    std::function<FrameInput(std::size_t frame, bool with_labels)> read;
    /// Frame f's grid, handed over (the callee may keep it); frames come in order, one call at a
    /// time.
    std::function<void(std::size_t frame, core::OccupancyGrid&& grid)> write;
    /// After each frame of pass 1 (objects) and each decoded frame of pass 2; may be empty.
    std::function<void(int pass, std::size_t frames_done)> progress;
};

struct StreamStats {
    ReconstructionStats reconstruction;  ///< as SceneReconstruction counts them
    std::size_t peak_live_cells = 0;     ///< world cells still accumulating, at most
    std::size_t peak_live_surfels = 0;   ///< world surfels waiting for or in use by a decode
    std::size_t max_decode_lag = 0;      ///< frames fused ahead of the one decoded, at most
};

/// Every frame's grid, identical to SceneReconstruction's (integrate all, finalize, decode
/// each). Throws std::invalid_argument as SceneReconstruction does (bad config, tracks, label or
/// cloud counts).
StreamStats reconstruct_streamed(const OccupancyConfig& config,
                                 const core::SequenceInfo& info,
                                 const std::vector<core::FramePose>& poses,
                                 const std::vector<core::Track>& tracks,
                                 const StreamCallbacks& io);

}  // namespace zopp::occupancy
