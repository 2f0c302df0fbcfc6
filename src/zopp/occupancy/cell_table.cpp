// SPDX-License-Identifier: MIT
#include "zopp/occupancy/cell_table.hpp"

namespace zopp::occupancy::detail {
namespace {

constexpr std::int64_t kAxisOffset = 32768;

}  // namespace

void CellTable::clear() {
    *this = CellTable();
    keys_.shrink_to_fit();
}

void CellTable::rehash(std::size_t capacity) {
    keys_.assign(capacity, kEmptyKey);
    slots_.assign(capacity, 0);
    mask_ = capacity - 1;
    for (std::size_t s = 0; s < cell_keys_.size(); ++s) {
        std::size_t i = core::splitmix64_finalize(cell_keys_[s]) & mask_;
        while (keys_[i] != kEmptyKey)
            i = (i + 1) & mask_;
        keys_[i] = cell_keys_[s];
        slots_[i] = static_cast<std::uint32_t>(s);
    }
}

bool pack_key(std::uint32_t map, const std::array<std::int64_t, 3>& cell, std::uint64_t& key) {
    key = static_cast<std::uint64_t>(map) << 48;
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const std::int64_t c = cell[axis] + kAxisOffset;
        if (c < 0 || c > 65535) return false;
        key |= static_cast<std::uint64_t>(c) << (32 - 16 * axis);
    }
    return true;
}

std::array<std::int64_t, 3> unpack_cell(std::uint64_t key) {
    std::array<std::int64_t, 3> cell{};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        cell[axis] = static_cast<std::int64_t>((key >> (32 - 16 * axis)) & 0xffffU) - kAxisOffset;
    }
    return cell;
}

}  // namespace zopp::occupancy::detail
