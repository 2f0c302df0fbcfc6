// SPDX-License-Identifier: MIT
#include "zopp/occupancy/world_stream.hpp"

#include <algorithm>
#include <stdexcept>

#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

bool is_world(const Record& r) {
    return r.key != kEmptyKey && map_of(r.key) == 0;
}

// A surfel's mean lies in its cell (up to rounding), so its tile is within this many tiles of
// the tile of the cell's centre.
std::int64_t surfel_reach_tiles(double cell_m) {
    return 1 + static_cast<std::int64_t>(cell_m / kTileM);
}

}  // namespace

void TilePlanner::note(std::size_t frame, std::span<const Record> records) {
    std::uint64_t last = kEmptyKey;
    for (const Record& r : records) {
        if (!is_world(r) || r.tile == last) continue;  // neighbours mostly share a tile
        last = r.tile;
        last_contribution_[r.tile] = frame;  // frames come in order: the last one wins
    }
}

TilePlan TilePlanner::plan(std::vector<TileRect> rects, double cell_m) const {
    TilePlan plan;
    const std::size_t n = rects.size();
    plan.complete_after.resize(n);
    plan.free_after.resize(n);
    plan.decodable_after.resize(n);
    std::unordered_map<std::uint64_t, std::size_t> last_need;
    const std::int64_t reach = surfel_reach_tiles(cell_m);
    std::size_t ready = 0;
    for (std::size_t f = 0; f < n; ++f) {
        const TileRect& r = rects[f];
        for (std::int64_t tx = r.x0; tx <= r.x1; ++tx) {
            for (std::int64_t ty = r.y0; ty <= r.y1; ++ty) {
                plan.first_need.try_emplace(tile_key(tx, ty), f);
                last_need[tile_key(tx, ty)] = f;
            }
        }
        for (std::int64_t tx = r.x0 - reach; tx <= r.x1 + reach; ++tx) {
            for (std::int64_t ty = r.y0 - reach; ty <= r.y1 + reach; ++ty) {
                const auto it = last_contribution_.find(tile_key(tx, ty));
                if (it != last_contribution_.end()) ready = std::max(ready, it->second);
            }
        }
        plan.decodable_after[f] = ready;
    }
    for (const auto& [tile, frame] : last_contribution_)
        plan.complete_after[frame].push_back(tile);
    for (const auto& [tile, frame] : last_need)
        plan.free_after[frame].push_back(tile);
    for (std::vector<std::uint64_t>& tiles : plan.complete_after)
        std::sort(tiles.begin(), tiles.end());  // the order does not matter; keep it canonical
    plan.rects = std::move(rects);
    return plan;
}

// Buckets the world records by cell tile (a counting sort: each bucket in point order).
void StreamedWorld::group(const std::vector<Record>& records) {
    ++stamp_;
    touched_.clear();
    slot_of_.resize(records.size());
    start_.assign(1, 0);
    std::uint64_t last = kEmptyKey;
    CellTile* tile = nullptr;
    for (std::size_t i = 0; i < records.size(); ++i) {
        const Record& r = records[i];
        if (!is_world(r)) continue;
        if (r.tile != last) {
            last = r.tile;
            tile = &cells_[r.tile];
            if (tile->stamp != stamp_) {
                tile->stamp = stamp_;
                tile->slot = static_cast<std::uint32_t>(touched_.size());
                touched_.push_back(tile);
                start_.push_back(0);
            }
        }
        slot_of_[i] = tile->slot;
        ++start_[tile->slot + 1];
    }
    for (std::size_t k = 1; k < start_.size(); ++k)
        start_[k] += start_[k - 1];
    order_.resize(start_.back());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < records.size(); ++i)
        if (is_world(records[i])) order_[fill[slot_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void StreamedWorld::fuse(const std::vector<Record>& records) {
    group(records);
    parallel::parallel_for_all(touched_.size(), [&](std::size_t slot) {
        CellTable& table = touched_[slot]->cells;
        for (std::size_t k = start_[slot]; k < start_[slot + 1]; ++k) {
            const Record& r = records[order_[k]];
            accumulate(r, table.at(r.key));
        }
    });
}

void StreamedWorld::complete(std::size_t frame, std::size_t next_decode) {
    for (const std::uint64_t key : plan_.complete_after[frame]) {
        const auto it = cells_.find(key);
        if (it == cells_.end()) continue;
        const CellTable& table = it->second.cells;
        for (std::size_t i = 0; i < table.size(); ++i) {
            const Surfel surfel = make_surfel(table.key(i), table.data(i), cell_m_);
            ++completed_;
            const std::uint64_t tile = surfel_tile(surfel);
            const auto need = plan_.first_need.find(tile);
            if (need == plan_.first_need.end()) continue;  // no grid overlaps its tile
            if (need->second < next_decode)
                throw std::logic_error("occupancy: a surfel completed after its tile was decoded");
            surfels_[tile].pending.emplace_back(table.key(i), surfel);
        }
        cells_.erase(it);
    }
}

std::vector<std::span<const Surfel>> StreamedWorld::tiles(const TileRect& rect) {
    std::vector<std::span<const Surfel>> out;
    for (std::int64_t tx = rect.x0; tx <= rect.x1; ++tx) {
        for (std::int64_t ty = rect.y0; ty <= rect.y1; ++ty) {
            const auto it = surfels_.find(tile_key(tx, ty));
            if (it == surfels_.end()) continue;
            SurfelTile& tile = it->second;
            if (!tile.sorted) {  // complete: every cell tile it draws on was (decodable_after)
                std::sort(tile.pending.begin(), tile.pending.end(),
                          [](const auto& a, const auto& b) { return a.first < b.first; });
                tile.surfels.reserve(tile.pending.size());
                for (const auto& entry : tile.pending)
                    tile.surfels.push_back(entry.second);
                tile.pending = decltype(tile.pending)();  // frees it (`= {}` would not)
                tile.sorted = true;
            }
            out.emplace_back(tile.surfels);
        }
    }
    return out;
}

void StreamedWorld::free_after(std::size_t frame) {
    for (const std::uint64_t key : plan_.free_after[frame])
        surfels_.erase(key);
}

std::size_t StreamedWorld::live_cells() const {
    std::size_t n = 0;
    for (const auto& [key, tile] : cells_)
        n += tile.cells.size();
    return n;
}

std::size_t StreamedWorld::live_surfels() const {
    std::size_t n = 0;
    for (const auto& [key, tile] : surfels_)
        n += tile.pending.size() + tile.surfels.size();
    return n;
}

}  // namespace zopp::occupancy::detail
