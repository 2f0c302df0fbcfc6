// SPDX-License-Identifier: MIT
#include "zopp/core/occupancy_grid.hpp"

#include <gtest/gtest.h>

namespace zopp::core {
namespace {

TEST(GridSpec, Occ3dDefaults) {
    const GridSpec spec;
    EXPECT_EQ(spec.dims(), (std::array<std::size_t, 3>{200, 200, 16}));
}

TEST(GridSpec, VoxelOfAndCentre) {
    const GridSpec spec;
    EXPECT_EQ(spec.voxel_of({-40.0, -40.0, -1.0}), (std::array<std::size_t, 3>{0, 0, 0}));
    EXPECT_EQ(spec.voxel_of({0.0, 0.0, 0.0}), (std::array<std::size_t, 3>{100, 100, 2}));
    EXPECT_EQ(spec.voxel_of({39.99, 39.99, 5.39}), (std::array<std::size_t, 3>{199, 199, 15}));
    EXPECT_FALSE(spec.voxel_of({40.0, 0.0, 0.0}).has_value());
    EXPECT_FALSE(spec.voxel_of({0.0, 0.0, -1.01}).has_value());
    EXPECT_FALSE(spec.voxel_of({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}).has_value());
    // Centre = min + 0.4 * (index + 0.5): (-40 + 40.2, -40 + 40.2, -1 + 1.0).
    const Eigen::Vector3d centre = spec.voxel_center(100, 100, 2);
    EXPECT_NEAR(centre.x(), 0.2, 1e-12);
    EXPECT_NEAR(centre.y(), 0.2, 1e-12);
    EXPECT_NEAR(centre.z(), 0.0, 1e-12);
}

TEST(OccupancyGrid, EmptyIsFree) {
    const OccupancyGrid grid = OccupancyGrid::empty(GridSpec{});
    EXPECT_EQ(grid.num_voxels(), 640'000U);
    EXPECT_EQ(grid.semantics.size(), grid.num_voxels());
    EXPECT_EQ(grid.flow.size(), 2 * grid.num_voxels());
    EXPECT_EQ(grid.index(0, 0, 1), 1U);
    EXPECT_EQ(grid.index(0, 1, 0), 16U);
    EXPECT_EQ(grid.index(1, 0, 0), 3200U);
}

}  // namespace
}  // namespace zopp::core
