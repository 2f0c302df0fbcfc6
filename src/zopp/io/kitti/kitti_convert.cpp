// SPDX-License-Identifier: MIT
#include "zopp/io/kitti/kitti_convert.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/kitti/kitti_format.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::kitti {
namespace {

constexpr const char* kLidarName = "velodyne";
constexpr const char* kCameraName = "image_2";

// label_2/<id>.txt: one object per line, the fields read_object_fields() reads. Every object is
// its own track (the object layout has no track ids).
std::vector<core::Track> read_labels(const std::filesystem::path& path,
                                     const core::SE3& T_vehicle_rect,
                                     const core::PointCloud& cloud) {
    std::vector<core::Track> tracks;
    std::istringstream text(read_file_text(path));
    std::string line;
    std::size_t line_number = 0;
    while (std::getline(text, line)) {
        ++line_number;
        std::istringstream fields(line);
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        ObjectLabel label = read_object_fields(fields, path, line_number, T_vehicle_rect);
        if (!label.class_id) continue;  // DontCare, Misc
        label.box.num_points = count_points_in(label.box.box, cloud);
        core::Track track;
        track.id = static_cast<std::uint32_t>(tracks.size() + 1);
        track.class_id = *label.class_id;
        track.boxes.push_back(label.box);
        tracks.push_back(track);
    }
    return tracks;
}

}  // namespace

std::optional<core::ClassId> class_of_type(std::string_view type) {
    using core::ClassId;
    if (type == "Car" || type == "Van") return ClassId::kCar;
    if (type == "Truck") return ClassId::kTruck;
    if (type == "Tram") return ClassId::kOtherVehicle;
    if (type == "Pedestrian" || type == "Person_sitting") return ClassId::kPedestrian;
    if (type == "Cyclist") return ClassId::kBicyclist;
    // zopp's other thing classes, as `zopp export --to kitti` writes them ("Bus", "Sign",
    // "Construction_cone", ...): the class name with a capital first letter.
    if (!type.empty() && std::isupper(static_cast<unsigned char>(type[0]))) {
        std::string name(type);
        name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
        const std::optional<ClassId> id = core::class_from_name(name);
        if (id && core::is_thing(*id)) return id;
    }
    return std::nullopt;
}

void convert_kitti(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress) {
    if (is_tracking_layout(input)) {
        convert_kitti_tracking(input, out, progress);
        return;
    }
    const std::filesystem::path velodyne = input / "velodyne";
    if (!std::filesystem::is_directory(velodyne) ||
        !std::filesystem::is_directory(input / "calib")) {
        throw InputError(input,
                         "not a KITTI object or tracking folder: expected calib/ and velodyne/");
    }
    std::vector<std::string> ids;
    for (const auto& entry : std::filesystem::directory_iterator(velodyne)) {
        if (entry.path().extension() == ".bin") ids.push_back(entry.path().stem().string());
    }
    if (ids.empty()) throw InputError(velodyne, "no <frame id>.bin files");
    std::sort(ids.begin(), ids.end());
    const core::SE3 T_vehicle_velodyne = T_vehicle_velo();
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const std::string& id = ids[i];
        report(progress, static_cast<double>(i) / static_cast<double>(ids.size()));
        const CameraCalibration calib = read_camera_calibration(
            CalibFile(input / "calib" / (id + ".txt")), "R0_rect", "Tr_velo_to_cam");
        const std::filesystem::path sequence = out / id;
        core::SequenceInfo info;
        info.name = "kitti-" + id;
        info.frame_count = 1;
        info.lidars.push_back({kLidarName, T_vehicle_velodyne});
        const std::filesystem::path image = input / "image_2" / (id + ".png");
        if (std::filesystem::exists(image)) {
            const ImageSize size = read_image_size(image);
            info.cameras.push_back({kCameraName,
                                    core::PinholeCamera(size.width_px, size.height_px, calib.K2),
                                    T_vehicle_velodyne * calib.T_cam2_velo().inverse()});
            write_file_atomic(frame_folder(sequence, 0) / (std::string(kCameraName) + ".png"),
                              read_file_bytes(image));
        }
        const core::PointCloud cloud = read_velodyne(velodyne / (id + ".bin"));
        write_lidar_file(lidar_file(sequence, 0, kLidarName), cloud);
        write_poses(sequence, {core::FramePose{0, 0.0, core::SE3()}});
        const std::filesystem::path label = input / "label_2" / (id + ".txt");
        if (!std::filesystem::exists(label)) {
            write_sequence_info(sequence, info);
            continue;
        }
        // KITTI has boxes but no per-point labels: gt/points/ are the points inside the boxes.
        const core::SE3 T_vehicle_rect = T_vehicle_velodyne * calib.T_rect_velo.inverse();
        const std::vector<core::Track> tracks = read_labels(label, T_vehicle_rect, cloud);
        std::vector<core::PointLabel> labels;
        append_labels_from_boxes(cloud, label_boxes_of_frame(tracks, 0), labels);
        write_point_labels(sequence / "gt" / "points" / (frame_stem(0) + ".bin"), labels);
        write_boxes(sequence / "gt" / "boxes.json", tracks);
        write_sequence_info(sequence, info, kPointLabelsFromBoxes);
    }
}

}  // namespace zopp::io::kitti
