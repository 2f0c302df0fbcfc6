// SPDX-License-Identifier: MIT
#include "zopp/io/sequence_check.hpp"

#include "zopp/io/image_io.hpp"
#include "zopp/io/lidar_io.hpp"

namespace zopp::io {

PrecheckReport precheck_sequence(const SequenceReader& sequence) {
    const core::SequenceInfo& info = sequence.info();
    PrecheckReport report;
    for (std::size_t frame = 0; frame < info.frame_count; ++frame) {
        for (const core::LidarSensor& lidar : info.lidars) {
            (void)lidar_file_points(lidar_file(sequence.path(), frame, lidar.name));
            ++report.lidar_files;
        }
        for (const core::CameraSensor& camera : info.cameras) {
            const std::filesystem::path path = camera_file(sequence.path(), frame, camera.name);
            const ImageSize size = read_image_size(path);
            check_image_size(path, camera, size.width_px, size.height_px);
            ++report.image_files;
        }
    }
    return report;
}

}  // namespace zopp::io
