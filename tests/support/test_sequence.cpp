// SPDX-License-Identifier: MIT
#include "support/test_sequence.hpp"

#include <cmath>

#include "zopp/io/sequence_io.hpp"

namespace zopp::test {

core::SequenceInfo test_sequence_info(std::size_t frame_count) {
    core::SequenceInfo info;
    info.name = "test_drive";
    info.frame_count = frame_count;
    info.frame_rate_hz = 10.0;
    info.lidars.push_back({"TOP", core::SE3(Eigen::Matrix3d::Identity(), {1.5, 0.0, 2.1})});
    // Vehicle (x fwd, y left, z up) -> camera (x right, y down, z fwd).
    Eigen::Matrix3d R_vehicle_camera;
    R_vehicle_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const core::Distortion radtan{
        core::DistortionModel::kRadialTangential, -0.05, 0.01, 0.001, -0.0005, 0.0};
    info.cameras.push_back({"FRONT", core::PinholeCamera(64, 48, {50.0, 50.0, 32.0, 24.0}),
                            core::SE3(R_vehicle_camera, {1.6, 0.0, 1.6})});
    info.cameras.push_back({"FRONT_LEFT",
                            core::PinholeCamera(64, 48, {52.5, 51.25, 31.5, 23.75}, radtan),
                            core::SE3::from_yaw(0.7, {1.5, 0.2, 1.6}) *
                                core::SE3(R_vehicle_camera, Eigen::Vector3d::Zero())});
    return info;
}

std::vector<core::FramePose> test_poses(std::size_t frame_count) {
    std::vector<core::FramePose> poses;
    for (std::size_t i = 0; i < frame_count; ++i) {
        const double t = 0.1 * static_cast<double>(i);
        poses.push_back({i, 1000.0 + t, core::SE3::from_yaw(0.01 * t, {8.0 * t, 0.1 * t, 0.0})});
    }
    return poses;
}

core::Frame test_frame(const core::SequenceInfo& info, std::size_t index) {
    core::Frame frame;
    frame.pose = test_poses(index + 1).back();
    for (std::size_t l = 0; l < info.lidars.size(); ++l) {
        core::PointCloud cloud;
        for (int i = 0; i < 100 + static_cast<int>(index); ++i) {
            const float angle = 0.0628F * static_cast<float>(i);
            cloud.points.push_back({10.0F * std::cos(angle), 10.0F * std::sin(angle),
                                    -1.5F + 0.01F * static_cast<float>(i),
                                    static_cast<float>(i % 7)});
        }
        frame.lidar.push_back(std::move(cloud));
    }
    for (const core::CameraSensor& camera : info.cameras) {
        core::Image8 image;
        image.width_px = camera.model.width_px();
        image.height_px = camera.model.height_px();
        image.channels = 3;
        for (int v = 0; v < image.height_px; ++v) {
            for (int u = 0; u < image.width_px; ++u) {
                image.pixels.push_back(static_cast<std::uint8_t>(u * 4));
                image.pixels.push_back(static_cast<std::uint8_t>(v * 5));
                image.pixels.push_back(static_cast<std::uint8_t>(index * 40 + 10));
            }
        }
        frame.images.push_back(std::move(image));
    }
    return frame;
}

void write_test_sequence(const std::filesystem::path& folder, std::size_t frame_count) {
    const core::SequenceInfo info = test_sequence_info(frame_count);
    io::write_sequence_info(folder, info);
    io::write_poses(folder, test_poses(frame_count));
    for (std::size_t i = 0; i < frame_count; ++i)
        io::write_frame(folder, info, test_frame(info, i));
}

}  // namespace zopp::test

#include "zopp/io/boxes_io.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"

namespace zopp::test {

void write_test_ground_truth(const std::filesystem::path& folder, std::size_t frame_count) {
    const core::SequenceInfo info = test_sequence_info(frame_count);
    core::Track car{1, core::ClassId::kCar, core::MotionState::kDynamic, {}};
    core::Track person{2, core::ClassId::kPedestrian, core::MotionState::kStatic, {}};
    for (std::size_t f = 0; f < frame_count; ++f) {
        const double x = 12.0 + 0.8 * static_cast<double>(f);
        car.boxes.push_back({f, {{x, -2.0, 0.8}, {4.5, 1.9, 1.6}, 0.05}, 1.0, 120, 0});
        person.boxes.push_back({f, {{6.0, 5.0, 0.9}, {0.7, 0.7, 1.8}, 1.2}, 1.0, 30, 0});
    }
    // A car no LiDAR point sees (fully occluded): don't-care ground truth for the evaluator.
    core::Track hidden{3, core::ClassId::kCar, core::MotionState::kStatic, {}};
    for (std::size_t f = 0; f < frame_count; ++f) {
        hidden.boxes.push_back({f, {{30.0, 8.0, 0.8}, {4.4, 1.8, 1.5}, 0.0}, 1.0, 0, 0});
    }
    io::write_boxes(folder / "gt" / "boxes.json", {car, person, hidden});
    for (std::size_t f = 0; f < frame_count; ++f) {
        const core::Frame frame = test_frame(info, f);
        std::vector<core::PointLabel> labels;
        for (const core::PointCloud& cloud : frame.lidar) {
            for (const core::PointXYZI& p : cloud.points) {
                if (p.x > 0.0F && p.y < 0.0F) {
                    labels.push_back({static_cast<std::uint16_t>(core::ClassId::kCar), 0, 1});
                } else if (p.z < -1.0F) {
                    labels.push_back({static_cast<std::uint16_t>(core::ClassId::kRoad), 0, 0});
                } else {
                    labels.push_back({static_cast<std::uint16_t>(core::ClassId::kBuilding), 0, 0});
                }
            }
        }
        io::write_point_labels(folder / "gt" / "points" / (io::frame_stem(f) + ".bin"), labels);
        core::OccupancyGrid grid = core::OccupancyGrid::empty(core::GridSpec{});
        for (std::size_t ix = 100; ix < 130; ++ix) {
            for (std::size_t iy = 90; iy < 110; ++iy) {
                for (std::size_t iz = 0; iz < grid.dims[2]; ++iz)
                    grid.mask_camera[grid.index(ix, iy, iz)] = 1;
                grid.semantics[grid.index(ix, iy, 2)] =
                    static_cast<std::uint8_t>(core::ClassId::kRoad);
            }
        }
        for (std::size_t ix = 130 + f; ix < 140 + f; ++ix) {
            for (std::size_t iz = 3; iz < 7; ++iz) {
                const std::size_t i = grid.index(ix, 95, iz);
                grid.semantics[i] = static_cast<std::uint8_t>(core::ClassId::kCar);
                grid.mask_camera[i] = 1;
                grid.flow[2 * i] = 8.0F;
            }
        }
        io::write_occupancy(folder / "gt" / "occupancy" / (io::frame_stem(f) + ".npz"), grid);
    }
}

}  // namespace zopp::test
