// SPDX-License-Identifier: MIT
// The beam tables of the LiDAR models the converters know: sequence.json's beam_elevations_deg
// (docs/formats.md) where a dataset names its sensor but does not calibrate each beam. The
// boxes stage needs the beams a frame cannot show: a beam that only ever sees the sky returns
// nothing, so its elevation cannot be estimated from the returns (boxes/beams.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace zopp::io {

/// Velodyne HDL-32E (nuScenes' LIDAR_TOP): 32 beams from -30.67 to +10.67 degrees, 4/3 degree
/// apart (Velodyne's HDL-32E datasheet and user manual: "+10.67 to -30.67 degrees", 1.33-degree
/// vertical resolution; nuScenes, Caesar et al. 2020, Table 1: the same field of view).
[[nodiscard]] inline std::vector<double> hdl32e_beam_elevations_deg() {
    std::vector<double> e;
    // Three decimals, as the datasheet gives them; 4/3 exactly would print 17 digits.
    for (int k = 0; k < 32; ++k)
        e.push_back(std::round((-92.0 + 4.0 * k) / 3.0 * 1000.0) / 1000.0);
    return e;
}

/// Velodyne VLP-32C (Argoverse 2's up_lidar and down_lidar): 32 beams from -25 to +15 degrees,
/// densest (1/3 degree) around the horizon. The vertical angles of the VLP-32C user manual's
/// laser table (Velodyne VLP-32C User Manual, "Laser ID and vertical angle"), ascending.
[[nodiscard]] inline std::vector<double> vlp32c_beam_elevations_deg() {
    static constexpr std::array<double, 32> kTable = {
        -25.0, -15.639, -11.31, -8.843, -7.254, -6.148, -5.333, -4.667, -4.0,   -3.667, -3.333,
        -3.0,  -2.667,  -2.333, -2.0,   -1.667, -1.333, -1.0,   -0.667, -0.333, 0.0,    0.333,
        0.667, 1.0,     1.333,  1.667,  2.333,  3.333,  4.667,  7.0,    10.333, 15.0};
    static_assert(std::is_sorted(kTable.begin(), kTable.end()));
    return {kTable.begin(), kTable.end()};
}

}  // namespace zopp::io
