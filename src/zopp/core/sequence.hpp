// SPDX-License-Identifier: MIT
// The sequence/frame model: what a logged drive is, independent of how it is stored
// (the zopp-sequence/1 folder of docs/formats.md is its on-disk form).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "zopp/core/camera.hpp"
#include "zopp/core/image.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/se3.hpp"

namespace zopp::core {

struct LidarSensor {
    std::string name;
    SE3 T_vehicle_lidar;
    /// The elevations (degrees, ascending, in the LiDAR's own frame) of its beams where the
    /// source says or the sensor model is known (docs/formats.md); empty: unknown, the boxes
    /// stage estimates them from the returns. A beam that only ever sees the sky returns
    /// nothing, so only a table knows it is there.
    std::vector<double> beam_elevations_deg = {};
};

struct CameraSensor {
    std::string name;
    PinholeCamera model;
    SE3 T_vehicle_camera;  ///< camera axes are OpenCV's: x right, y down, z forward
};

/// What is fixed over a sequence: one calibration, one frame rate.
struct SequenceInfo {
    std::string name;
    std::size_t frame_count = 0;
    double frame_rate_hz = 10.0;
    std::vector<LidarSensor> lidars;
    std::vector<CameraSensor> cameras;
};

/// The ego pose of one frame.
struct FramePose {
    std::size_t index = 0;
    double timestamp_s = 0.0;
    SE3 T_world_vehicle;
};

/// One frame's sensor data: LiDAR clouds in the vehicle frame, in SequenceInfo::lidars order,
/// and camera images in SequenceInfo::cameras order.
struct Frame {
    FramePose pose;
    std::vector<PointCloud> lidar;
    std::vector<Image8> images;

    /// Total number of LiDAR points over all LiDARs (the length of a points/NNNNNN.bin).
    [[nodiscard]] std::size_t num_points() const {
        std::size_t n = 0;
        for (const PointCloud& cloud : lidar)
            n += cloud.size();
        return n;
    }
};

}  // namespace zopp::core
