// SPDX-License-Identifier: MIT
#include "zopp/occupancy/tiles.hpp"

namespace zopp::occupancy::detail {

TileRect grid_tiles(const core::GridSpec& spec,
                    const Eigen::Vector3d& origin,
                    const core::SE3& T_world_vehicle) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
    for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d c((corner & 1) ? spec.max_m.x() : spec.min_m.x(),
                                (corner & 2) ? spec.max_m.y() : spec.min_m.y(),
                                (corner & 4) ? spec.max_m.z() : spec.min_m.z());
        const Eigen::Vector3d w = T_world_vehicle * c - origin;
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
    }
    return {tile_index(lo.x()), tile_index(hi.x()), tile_index(lo.y()), tile_index(hi.y())};
}

}  // namespace zopp::occupancy::detail
