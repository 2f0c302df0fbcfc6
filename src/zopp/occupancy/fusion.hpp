// SPDX-License-Identifier: MIT
// Surfel fusion (paper 3.4, in place of the neural reconstruction): every frame's labelled points
// are accumulated into the cells of the static world (world frame) or of the moving track whose
// box holds them (box frame); finalize turns the cells into surfels, the world's grouped in
// tiles for decoding (tiles.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/labels.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/occupancy/cell_table.hpp"
#include "zopp/occupancy/flow.hpp"
#include "zopp/occupancy/surfel.hpp"
#include "zopp/occupancy/tiles.hpp"

namespace zopp::occupancy::detail {

/// One integrated point, computed in parallel, applied by its shard.
struct Record {
    std::uint64_t key = kEmptyKey;
    std::array<float, 3> offset{};
    std::array<float, 3> view{};
    std::uint16_t cls = 0;
    std::uint16_t shard = 0;
    std::uint64_t tile = 0;  ///< world cells: the tile_key of the cell centre's tile
};

/// The scene being fused, and the work arrays of one frame (kept between frames).
struct Fusion {
    std::array<CellTable, kShards> shards;
    std::vector<Record> records;
    std::vector<std::uint32_t> order;  ///< records grouped by shard, in point order
};

/// What fuse_frame needs of one frame.
struct FusionFrame {
    core::SE3 T_world_vehicle;
    /// T_world_vehicle's translation relative to the origin (world cells are relative to it).
    Eigen::Vector3d t_rel = Eigen::Vector3d::Zero();
    const std::vector<FrameBox>* boxes = nullptr;  ///< the frame's moving boxes
    std::span<const std::uint32_t> moving_ids;     ///< sorted
    double cell_m = 0.2;
    double box_margin_m = 0.15;
    double ground_clearance_m = 0.2;
};

struct PointCounts {
    std::size_t static_points = 0;
    std::size_t object_points = 0;
    std::size_t dropped_points = 0;
};

/// The records of one frame's clouds (vehicle frame, SequenceInfo::lidars order) with their
/// labels (concatenated in that order; the caller checked the counts), into records (resized;
/// in parallel; a point that is not fused keeps kEmptyKey). Reads only the frame: frames can be
/// recorded concurrently, each into its own records.
[[nodiscard]] PointCounts record_frame(const FusionFrame& frame,
                                       std::span<const core::LidarSensor> lidars,
                                       std::span<const core::PointCloud> clouds,
                                       std::span<const core::PointLabel> labels,
                                       std::vector<Record>& records);

/// Adds one record to its cell (in point order: the sums then do not depend on the threads).
void accumulate(const Record& r, Accum& a);

/// Which of the records apply_records adds to the shards (records: one frame's, in point order).
enum class MapsToFuse { kAll, kObjects };
void apply_records(std::span<const Record> records, MapsToFuse maps, Fusion& fusion);

/// record_frame, then apply_records of every map.
[[nodiscard]] PointCounts fuse_frame(const FusionFrame& frame,
                                     std::span<const core::LidarSensor> lidars,
                                     std::span<const core::PointCloud> clouds,
                                     std::span<const core::PointLabel> labels,
                                     Fusion& fusion);

/// The finished surfel of one cell's accumulated points.
[[nodiscard]] Surfel make_surfel(std::uint64_t key, const Accum& a, double cell_m);
/// The tile_key of the tile holding a world surfel's mean.
[[nodiscard]] std::uint64_t surfel_tile(const Surfel& surfel);

/// World surfels grouped in tiles for decoding.
struct Tile {
    std::int64_t x = 0;
    std::int64_t y = 0;
    std::size_t begin = 0;
    std::size_t end = 0;
};

struct WorldSurfels {
    std::vector<Surfel> surfels;  ///< sorted by tile, then cell
    std::vector<Tile> tiles;      ///< sorted by (x, y)
};

/// The surfels of each tile of rect that has any, in (x, y) order: what decode_frame reads.
[[nodiscard]] std::vector<std::span<const Surfel>> tile_spans(const WorldSurfels& world,
                                                              const TileRect& rect);

/// Turns the fused cells into surfels (the shards are emptied): the world's, returned, and each
/// moving track's, into moving[map - 1].surfels.
[[nodiscard]] WorldSurfels finalize_fusion(Fusion& fusion,
                                           std::vector<MovingTrack>& moving,
                                           double cell_m);

}  // namespace zopp::occupancy::detail
