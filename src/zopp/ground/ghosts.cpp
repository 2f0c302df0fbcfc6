// SPDX-License-Identifier: MIT
#include "zopp/ground/ghosts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zopp::ground {

namespace {

// Near enough that a 32-beam sensor's rings fill most 1 m cells with road returns.
constexpr double kNearRange_m = 20.0;

double cell_range_m(std::size_t i, std::size_t j, const GhostCone& cone) {
    const double x = cone.x0_m + (static_cast<double>(i) + 0.5) * cone.cell_m;
    const double y = cone.y0_m + (static_cast<double>(j) + 0.5) * cone.cell_m;
    return std::hypot(x, y);
}

}  // namespace

double near_road_height(const std::vector<float>& z,
                        std::size_t nx,
                        std::size_t ny,
                        const GhostCone& cone) {
    std::vector<float> near;
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i)
            if (!std::isnan(z[j * nx + i]) && cell_range_m(i, j, cone) <= kNearRange_m)
                near.push_back(z[j * nx + i]);
    if (near.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto q = near.begin() + static_cast<std::ptrdiff_t>(near.size() / 4);
    std::nth_element(near.begin(), q, near.end());
    return *q;
}

void drop_ghosts(std::vector<float>& z, std::size_t nx, std::size_t ny, const GhostCone& cone) {
    const double road = near_road_height(z, nx, ny, cone);
    if (std::isnan(road)) return;
    for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i) {
            float& c = z[j * nx + i];
            const double floor_m =
                road - 2.0 * cone.tol_m - cone.max_slope * cell_range_m(i, j, cone);
            if (!std::isnan(c) && static_cast<double>(c) < floor_m)
                c = std::numeric_limits<float>::quiet_NaN();
        }
    }
}

}  // namespace zopp::ground
