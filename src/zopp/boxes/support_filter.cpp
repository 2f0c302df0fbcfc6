// SPDX-License-Identifier: MIT
#include "zopp/boxes/support_filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace zopp::boxes::detail {

void supported_points(std::span<const std::vector<Eigen::Vector3d>> world,
                      const BoxesConfig& config,
                      std::vector<Eigen::Vector3d>& all,
                      BoxesCounts& counts,
                      Scratch& s) {
    if (config.support_voxel_m <= 0.0 || config.support_min_frames < 2 ||
        world.size() < 2 * config.support_min_frames) {
        return;
    }
    // (voxel, frame) pairs, sorted: a voxel's distinct frames are then a run.
    auto& keys = s.voxel_frames;
    keys.clear();
    const double inv = 1.0 / config.support_voxel_m;
    const auto voxel_of = [inv](const Eigen::Vector3d& p) {
        return std::array<long, 3>{static_cast<long>(std::floor(p.x() * inv)),
                                   static_cast<long>(std::floor(p.y() * inv)),
                                   static_cast<long>(std::floor(p.z() * inv))};
    };
    for (std::size_t j = 0; j < world.size(); ++j)
        for (const Eigen::Vector3d& p : world[j])
            keys.emplace_back(voxel_of(p), j);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    auto& supported = s.supported_voxels;
    supported.clear();
    for (std::size_t a = 0; a < keys.size();) {
        std::size_t b = a;
        while (b < keys.size() && keys[b].first == keys[a].first)
            ++b;
        if (b - a >= config.support_min_frames) supported.push_back(keys[a].first);
        a = b;
    }
    std::vector<Eigen::Vector3d> kept;
    kept.reserve(all.size());
    for (const Eigen::Vector3d& p : all)
        if (std::binary_search(supported.begin(), supported.end(), voxel_of(p))) kept.push_back(p);
    if (2 * kept.size() < all.size()) return;
    counts.unsupported_points += all.size() - kept.size();
    all = std::move(kept);
}

}  // namespace zopp::boxes::detail
