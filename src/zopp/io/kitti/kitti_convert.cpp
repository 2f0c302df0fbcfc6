// SPDX-License-Identifier: MIT
#include "zopp/io/kitti/kitti_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "zopp/core/angle.hpp"
#include "zopp/core/box.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::kitti {
namespace {

constexpr const char* kLidarName = "velodyne";
constexpr const char* kCameraName = "image_2";

// calib/<id>.txt: "KEY: v1 v2 ..." lines (P0..P3 3x4, R0_rect 3x3, Tr_velo_to_cam 3x4, ...).
std::map<std::string, std::vector<double>> read_calib(const std::filesystem::path& path) {
    std::map<std::string, std::vector<double>> values;
    std::istringstream text(read_file_text(path));
    std::string line;
    while (std::getline(text, line)) {
        const std::size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::istringstream numbers(line.substr(colon + 1));
        std::vector<double> row;
        double v = 0.0;
        while (numbers >> v)
            row.push_back(v);
        values[line.substr(0, colon)] = row;
    }
    return values;
}

const std::vector<double>& calib_entry(const std::filesystem::path& path,
                                       const std::map<std::string, std::vector<double>>& calib,
                                       const std::string& key,
                                       std::size_t count) {
    const auto it = calib.find(key);
    if (it == calib.end()) throw InputError(path, "no " + key + " line");
    if (it->second.size() != count) {
        throw InputError(path, key + ": expected " + std::to_string(count) + " numbers, got " +
                                   std::to_string(it->second.size()));
    }
    return it->second;
}

// KITTI's matrices are printed with 7 significant digits, so their rotations are orthogonal
// only to about 1e-6: a matrix within 1e-3 of a rotation is snapped to the nearest one (SVD);
// anything further is refused.
Eigen::Matrix3d nearest_rotation(const std::filesystem::path& path,
                                 const std::string& key,
                                 const Eigen::Matrix3d& m) {
    if (((m.transpose() * m) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
        m.determinant() < 0.0) {
        throw InputError(path, key + ": not a rotation");
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return svd.matrixU() * svd.matrixV().transpose();
}

struct FrameCalibration {
    core::SE3 T_rect_velo;  // R0_rect * Tr_velo_to_cam: Velodyne -> rectified camera 0
    core::SE3 T_cam2_rect;  // rectified camera 0 -> rectified camera 2 (a translation)
    core::Intrinsics K2;
};

FrameCalibration read_frame_calibration(const std::filesystem::path& path) {
    const auto calib = read_calib(path);
    const std::vector<double>& p2 = calib_entry(path, calib, "P2", 12);
    const std::vector<double>& r0 = calib_entry(path, calib, "R0_rect", 9);
    const std::vector<double>& tr = calib_entry(path, calib, "Tr_velo_to_cam", 12);
    Eigen::Matrix3d R0;
    Eigen::Matrix3d R_tr;
    Eigen::Vector3d t_tr;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            R0(r, c) = r0[static_cast<std::size_t>(r * 3 + c)];
            R_tr(r, c) = tr[static_cast<std::size_t>(r * 4 + c)];
        }
        t_tr(r) = tr[static_cast<std::size_t>(r * 4 + 3)];
    }
    const core::SE3 rect_from_cam0(nearest_rotation(path, "R0_rect", R0), Eigen::Vector3d::Zero());
    const core::SE3 cam0_from_velo(nearest_rotation(path, "Tr_velo_to_cam", R_tr), t_tr);
    FrameCalibration out;
    out.T_rect_velo = rect_from_cam0 * cam0_from_velo;
    // P2 = K2 [I | t]: camera 2 differs from rectified camera 0 by a translation only.
    const double fx = p2[0];
    const double fy = p2[5];
    const double cx = p2[2];
    const double cy = p2[6];
    if (!(fx > 0.0 && fy > 0.0)) throw InputError(path, "P2: focal lengths must be positive");
    const double tz = p2[11];
    const Eigen::Vector3d t((p2[3] - cx * tz) / fx, (p2[7] - cy * tz) / fy, tz);
    out.T_cam2_rect = core::SE3(Eigen::Matrix3d::Identity(), t);
    out.K2 = {fx, fy, cx, cy};
    return out;
}

core::PointCloud read_velodyne(const std::filesystem::path& path, const core::SE3& T_vehicle_velo) {
    const std::vector<std::uint8_t> raw = read_file_bytes(path);
    if (raw.empty() || raw.size() % 16 != 0) {
        throw InputError(path, "expected float32 x, y, z, reflectance records (16 bytes)");
    }
    core::PointCloud cloud;
    cloud.points.resize(raw.size() / 16);
    std::memcpy(cloud.points.data(), raw.data(), raw.size());
    for (core::PointXYZI& p : cloud.points) {
        const Eigen::Vector3d v = T_vehicle_velo * Eigen::Vector3f(p.x, p.y, p.z);
        p.x = static_cast<float>(v.x());
        p.y = static_cast<float>(v.y());
        p.z = static_cast<float>(v.z());
    }
    if (core::first_non_finite(cloud.points) != cloud.size()) {
        throw InputError(path, "a point is not finite");
    }
    return cloud;
}

// label_2/<id>.txt: type truncated occluded alpha left top right bottom h w l x y z rotation_y,
// location = bottom centre in rectified camera 0 coordinates (y down), rotation_y about y.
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
        std::string type;
        if (!(fields >> type)) continue;
        double v[14];
        for (double& value : v) {
            if (!(fields >> value)) {
                throw InputError(path, "line " + std::to_string(line_number) +
                                           ": expected a type and 14 numbers");
            }
        }
        const std::optional<core::ClassId> class_id = class_of_type(type);
        if (!class_id) continue;  // DontCare, Misc
        const double truncated = v[0];
        const double occluded = v[1];
        const double box_height_px = v[6] - v[4];
        const double h = v[7];
        const double w = v[8];
        const double l = v[9];
        const Eigen::Vector3d bottom_rect(v[10], v[11], v[12]);
        const double rotation_y = v[13];
        if (!(h > 0.0 && w > 0.0 && l > 0.0)) {
            throw InputError(path,
                             "line " + std::to_string(line_number) + ": size must be positive");
        }
        // The geometric centre is h/2 above the bottom centre: -y in the camera frame.
        const Eigen::Vector3d centre_rect = bottom_rect - Eigen::Vector3d(0.0, h / 2.0, 0.0);
        // The object's length axis: rotation_y = 0 points along camera +x, and a rotation about
        // +y (down) turns +x towards -z.
        const Eigen::Vector3d forward_rect(std::cos(rotation_y), 0.0, -std::sin(rotation_y));
        const Eigen::Vector3d forward = T_vehicle_rect.rotation() * forward_rect;
        core::TrackBox box;
        box.box.center = T_vehicle_rect * centre_rect;
        box.box.size = {l, w, h};
        box.box.heading_rad = core::wrap_angle_rad(std::atan2(forward.y(), forward.x()));
        // KITTI's "easy" (box >= 40 px tall, fully visible, truncation <= 0.15) is LEVEL_1, the
        // rest LEVEL_2.
        box.difficulty = box_height_px >= 40.0 && occluded == 0.0 && truncated <= 0.15 ? 1 : 2;
        const core::PointInBox inside(box.box);
        for (std::size_t p = 0; p < cloud.size(); ++p) {
            box.num_points += inside(cloud.xyz(p).cast<double>()) ? 1U : 0U;
        }
        core::Track track;
        track.id = static_cast<std::uint32_t>(tracks.size() + 1);
        track.class_id = *class_id;
        track.boxes.push_back(box);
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
    return std::nullopt;
}

void convert_kitti(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress) {
    const std::filesystem::path velodyne = input / "velodyne";
    if (!std::filesystem::is_directory(velodyne) ||
        !std::filesystem::is_directory(input / "calib")) {
        throw InputError(input, "not a KITTI object folder: expected calib/ and velodyne/");
    }
    std::vector<std::string> ids;
    for (const auto& entry : std::filesystem::directory_iterator(velodyne)) {
        if (entry.path().extension() == ".bin") ids.push_back(entry.path().stem().string());
    }
    if (ids.empty()) throw InputError(velodyne, "no <frame id>.bin files");
    std::sort(ids.begin(), ids.end());
    const core::SE3 T_vehicle_velo(Eigen::Matrix3d::Identity(),
                                   Eigen::Vector3d(0.0, 0.0, kVelodyneHeightM));
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const std::string& id = ids[i];
        report(progress, static_cast<double>(i) / static_cast<double>(ids.size()));
        const FrameCalibration calib = read_frame_calibration(input / "calib" / (id + ".txt"));
        const std::filesystem::path sequence = out / id;
        core::SequenceInfo info;
        info.name = "kitti-" + id;
        info.frame_count = 1;
        info.lidars.push_back({kLidarName, T_vehicle_velo});
        const std::filesystem::path image = input / "image_2" / (id + ".png");
        if (std::filesystem::exists(image)) {
            const core::Image8 decoded = read_image8(image, /*grey=*/true);
            const core::SE3 T_cam2_velo = calib.T_cam2_rect * calib.T_rect_velo;
            info.cameras.push_back(
                {kCameraName, core::PinholeCamera(decoded.width_px, decoded.height_px, calib.K2),
                 T_vehicle_velo * T_cam2_velo.inverse()});
            write_file_atomic(frame_folder(sequence, 0) / (std::string(kCameraName) + ".png"),
                              read_file_bytes(image));
        }
        const core::PointCloud cloud = read_velodyne(velodyne / (id + ".bin"), T_vehicle_velo);
        write_lidar_file(lidar_file(sequence, 0, kLidarName), cloud);
        write_sequence_info(sequence, info);
        write_poses(sequence, {core::FramePose{0, 0.0, core::SE3()}});
        const std::filesystem::path label = input / "label_2" / (id + ".txt");
        if (std::filesystem::exists(label)) {
            const core::SE3 T_vehicle_rect = T_vehicle_velo * calib.T_rect_velo.inverse();
            write_boxes(sequence / "gt" / "boxes.json", read_labels(label, T_vehicle_rect, cloud));
        }
    }
}

}  // namespace zopp::io::kitti
