// SPDX-License-Identifier: MIT
#include "zopp/lift/lift_workspace.hpp"

namespace zopp::lift {

LiftWorkspace::LiftWorkspace() : buffers_(new Buffers) {}
LiftWorkspace::~LiftWorkspace() {
    delete buffers_;
}

// Counting sort of indices by key: members[start[k] .. start[k + 1]) are the indices i, in
// ascending order, with keys[i] == k; indices whose key is kNone are left out.
void bucket_by_key(std::span<const std::int32_t> keys,
                   std::size_t num_keys,
                   std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& members) {
    start.assign(num_keys + 1, 0U);
    for (const std::int32_t k : keys)
        if (k != kNone) ++start[static_cast<std::size_t>(k) + 1];
    for (std::size_t k = 0; k < num_keys; ++k)
        start[k + 1] += start[k];
    members.resize(start[num_keys]);
    std::vector<std::uint32_t>& cursor = start;  // shifted by the scatter, restored below
    for (std::size_t i = 0; i < keys.size(); ++i)
        if (keys[i] != kNone)
            members[cursor[static_cast<std::size_t>(keys[i])]++] = static_cast<std::uint32_t>(i);
    for (std::size_t k = num_keys; k > 0; --k)
        cursor[k] = cursor[k - 1];
    cursor[0] = 0;
}

}  // namespace zopp::lift
