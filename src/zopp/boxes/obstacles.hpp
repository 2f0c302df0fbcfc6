// SPDX-License-Identifier: MIT
// A frame's LiDAR returns, thinned to one per small voxel and bucketed in bird's-eye-view cells,
// for counting the returns inside a box: how the boxes stage finds a static object in the frames
// where the 2D stage missed it (far away, or hidden from the cameras but not from the LiDAR,
// which sits higher). Pure: no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/box.hpp"
#include "zopp/core/point_cloud.hpp"

namespace zopp::boxes {

struct ObstacleConfig {
    double voxel_m = 0.1;         ///< one return kept per voxel (the count is of voxels)
    double cell_m = 1.0;          ///< bird's-eye-view bucket
    double half_extent_m = 80.0;  ///< returns beyond +-this (vehicle frame) are not kept
    double min_z_m = -3.0;        ///< returns outside [min_z, max_z] (vehicle frame) are not kept
    double max_z_m = 6.0;
};

class ObstacleIndex {
  public:
    ObstacleIndex() = default;
    /// points in the frame's vehicle frame; non-finite ones are skipped.
    ObstacleIndex(std::span<const core::PointXYZI> points_vehicle, const ObstacleConfig& config);

    [[nodiscard]] bool empty() const { return voxels_.empty(); }
    [[nodiscard]] std::size_t size() const { return voxels_.size(); }
    /// The number of kept returns inside box_vehicle, its footprint grown by margin_m on every
    /// side (a fitted box's faces pass through the returns that made it, and the voxels move them
    /// by up to half a voxel), whose z is at least z_floor_m (so that the road under a box's
    /// bottom face is not counted).
    [[nodiscard]] std::size_t count_in_box(const core::Box3& box_vehicle,
                                           double z_floor_m,
                                           double margin_m = 0.0) const;
    /// The same returns (their voxels' centres, vehicle frame), appended to out.
    void collect_in_box(const core::Box3& box_vehicle,
                        double z_floor_m,
                        double margin_m,
                        std::vector<Eigen::Vector3d>& out) const;

  private:
    template <typename Visit>
    void for_each_in_box(const core::Box3& box,
                         double z_floor_m,
                         double margin_m,
                         Visit&& visit) const;
    double voxel_m_ = 0.1;
    double cell_m_ = 1.0;
    double half_extent_m_ = 0.0;
    std::size_t cells_ = 0;  // per side
    // The cells holding returns, row (y) by row, in x order: row r's are
    // [row_first_[r], row_first_[r + 1]); cell i's x is cell_x_[i], its voxels
    // [cell_start_[i], cell_start_[i + 1]).
    std::vector<std::uint32_t> row_first_;  // cells_ + 1
    std::vector<std::uint16_t> cell_x_;
    std::vector<std::uint32_t> cell_start_;            // one more than cell_x_
    std::vector<std::array<std::int16_t, 3>> voxels_;  // voxel indices, bucketed by cell
};

/// The elevation (rad, from sensor_vehicle) of the highest return farther than 5 m
/// horizontally: a spinning LiDAR's highest beam. NaN without such returns.
[[nodiscard]] double top_beam_elevation(std::span<const core::PointXYZI> points_vehicle,
                                        const Eigen::Vector3d& sensor_vehicle);

}  // namespace zopp::boxes
