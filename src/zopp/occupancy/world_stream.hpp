// SPDX-License-Identifier: MIT
// The static world of a streamed reconstruction (stream.hpp), held only where some frame still
// needs it. Cells accumulate tile by tile (the tile of the cell's centre). A tile whose last
// contribution has been fused becomes surfels, filed under the tile of each surfel's mean (the
// tile a decode looks it up in, as in WorldSurfels); a tile that no later frame's grid overlaps
// is freed. The plan of when each happens comes from a first pass over the sequence.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "zopp/occupancy/cell_table.hpp"
#include "zopp/occupancy/fusion.hpp"
#include "zopp/occupancy/surfel.hpp"
#include "zopp/occupancy/tiles.hpp"

namespace zopp::occupancy::detail {

/// When each world tile is complete, needed and freed.
struct TilePlan {
    std::vector<TileRect> rects;  ///< per frame: grid_tiles of its pose
    /// Per frame: the cell tiles (tile_key) whose last contribution is that frame's.
    std::vector<std::vector<std::uint64_t>> complete_after;
    /// Per frame: the surfel tiles that no later frame's grid overlaps.
    std::vector<std::vector<std::uint64_t>> free_after;
    /// Surfel tile -> the first frame whose grid overlaps it (tiles no grid overlaps are absent).
    std::unordered_map<std::uint64_t, std::size_t> first_need;
    /// Per frame: it is decoded once this frame has been fused (non-decreasing): every cell tile
    /// whose surfels can fall in its grid's tiles is complete by then.
    std::vector<std::size_t> decodable_after;
};

/// Builds the plan: note() every frame's records (the first pass), then plan().
class TilePlanner {
  public:
    /// The cell tiles the frame's world records fall in.
    void note(std::size_t frame, std::span<const Record> records);
    /// rects: grid_tiles of every frame; cell_m: the world cell edge.
    [[nodiscard]] TilePlan plan(std::vector<TileRect> rects, double cell_m) const;

  private:
    std::unordered_map<std::uint64_t, std::size_t> last_contribution_;
};

class StreamedWorld {
  public:
    StreamedWorld(const TilePlan& plan, double cell_m) : plan_(plan), cell_m_(cell_m) {}

    /// Adds one frame's world records (in point order; the others are skipped): one task per
    /// cell tile, each in point order (sums independent of the thread count).
    void fuse(const std::vector<Record>& records);
    /// Turns the cell tiles whose last contribution was `frame` into surfels. next_decode: the
    /// first frame not decoded yet (a surfel a decoded frame would have needed is a logic error).
    void complete(std::size_t frame, std::size_t next_decode);
    /// The surfels of each tile of rect that has any, in (x, y) order, each sorted by cell key:
    /// decode_frame's world_tiles. Valid until the next call of any other member.
    [[nodiscard]] std::vector<std::span<const Surfel>> tiles(const TileRect& rect);
    /// Frees the surfel tiles no frame after `frame` needs.
    void free_after(std::size_t frame);

    [[nodiscard]] std::size_t live_cells() const;
    [[nodiscard]] std::size_t live_surfels() const;
    [[nodiscard]] std::size_t completed_surfels() const { return completed_; }

  private:
    struct CellTile {
        CellTable cells{256};
        std::size_t stamp = 0;   ///< the fuse call that last touched it (1-based)
        std::uint32_t slot = 0;  ///< its index among that call's touched tiles
    };
    struct SurfelTile {
        std::vector<std::pair<std::uint64_t, Surfel>> pending;  ///< (cell key, surfel)
        std::vector<Surfel> surfels;                            ///< sorted by cell key
        bool sorted = false;
    };
    void group(const std::vector<Record>& records);

    const TilePlan& plan_;
    double cell_m_;
    std::unordered_map<std::uint64_t, CellTile> cells_;
    std::unordered_map<std::uint64_t, SurfelTile> surfels_;
    std::size_t completed_ = 0;
    std::size_t stamp_ = 0;
    // One fuse call's work arrays (kept).
    std::vector<CellTile*> touched_;
    std::vector<std::uint32_t> slot_of_;  ///< per record: its tile's slot (world records)
    std::vector<std::size_t> start_;      ///< per slot: the first of its records in order_
    std::vector<std::uint32_t> order_;    ///< record indices grouped by slot, in point order
};

}  // namespace zopp::occupancy::detail
