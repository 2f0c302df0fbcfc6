// SPDX-License-Identifier: MIT
// The fused scene's storage: small cells (world frame, or a moving track's box frame) keyed by a
// packed 64-bit key, each accumulating the moments of the points that fell into it. The cells
// are split into a fixed number of shards by key hash, so that a frame is applied with one task
// per shard, each in point order: the sums (floating point included) do not depend on the
// thread count.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "zopp/core/hash.hpp"
#include "zopp/core/labels.hpp"

namespace zopp::occupancy::detail {

inline constexpr std::size_t kClasses = core::kNumClasses;
inline constexpr std::size_t kShards = 16;
inline constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

/// What one cell of the fused scene accumulates.
struct Accum {
    std::array<float, 3> offset{};  ///< sum of (point - cell centre)
    std::array<float, 3> view{};    ///< sum of unit vectors from the point to its sensor
    std::array<float, 6> moment{};  ///< sum of offset offset^T (xx, xy, xz, yy, yz, zz)
    std::uint32_t hits = 0;
    std::array<std::uint16_t, kClasses> votes{};  ///< saturating
};

/// The shard of a key (the top 4 bits of its hash).
[[nodiscard]] inline std::size_t shard_of(std::uint64_t key) {
    return static_cast<std::size_t>(core::splitmix64_finalize(key) >> 60);
}

/// Open addressing (linear probing) from a packed cell key to an Accum; cells keep their
/// insertion order.
class CellTable {
  public:
    /// capacity: the initial slot count, a power of two.
    explicit CellTable(std::size_t capacity = 1024) { rehash(capacity); }

    /// The cell of key, created empty on first use.
    Accum& at(std::uint64_t key) {
        if ((data_.size() + 1) * 10 > keys_.size() * 7) rehash(keys_.size() * 2);
        std::size_t i = core::splitmix64_finalize(key) & mask_;
        while (keys_[i] != kEmptyKey) {
            if (keys_[i] == key) return data_[slots_[i]];
            i = (i + 1) & mask_;
        }
        keys_[i] = key;
        slots_[i] = static_cast<std::uint32_t>(data_.size());
        data_.emplace_back();
        cell_keys_.push_back(key);
        return data_.back();
    }

    [[nodiscard]] std::size_t size() const { return data_.size(); }
    [[nodiscard]] std::uint64_t key(std::size_t i) const { return cell_keys_[i]; }
    [[nodiscard]] const Accum& data(std::size_t i) const { return data_[i]; }
    /// Frees everything.
    void clear();

  private:
    void rehash(std::size_t capacity);

    std::vector<std::uint64_t> keys_;
    std::vector<std::uint32_t> slots_;
    std::vector<std::uint64_t> cell_keys_;
    std::vector<Accum> data_;
    std::size_t mask_ = 0;
};

/// Cell keys: 16 bits of map (0 = the static world, k = the k-th moving track) and 16 bits per
/// axis of the cell index, offset by 2^15 (+-6.5 km at 0.2 m around the first pose). False if
/// the cell lies beyond that range.
[[nodiscard]] bool pack_key(std::uint32_t map,
                            const std::array<std::int64_t, 3>& cell,
                            std::uint64_t& key);
[[nodiscard]] std::array<std::int64_t, 3> unpack_cell(std::uint64_t key);
[[nodiscard]] inline std::uint32_t map_of(std::uint64_t key) {
    return static_cast<std::uint32_t>(key >> 48);
}

/// The centre of cell index `cell` along one axis, for cells of edge size_m.
[[nodiscard]] inline double cell_center(std::int64_t cell, double size_m) {
    return (static_cast<double>(cell) + 0.5) * size_m;
}

}  // namespace zopp::occupancy::detail
