// SPDX-License-Identifier: MIT
#include "zopp/io/av2/av2_convert.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/csv_table.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/gt_point_labels.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/lidar_models.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::av2 {
namespace {

constexpr double kDynamicSpeedMps = 0.5;              // as the other readers
constexpr std::int64_t kPoseToleranceNs = 5'000'000;  // a pose within 5 ms of the sweep
constexpr std::size_t kRecordBytes = 20;  // float32 x, y, z; u8 intensity, laser; u16; i32 offset
constexpr std::uint8_t kLasersPerLidar = 32;  // laser_number 0..31 up_lidar, 32..63 down_lidar

// qw, qx, qy, qz, tx_m, ty_m, tz_m columns: a rigid transform.
core::SE3 row_pose(const CsvTable& table, std::size_t row) {
    const Eigen::Quaterniond q(
        table.number(row, table.column("qw")), table.number(row, table.column("qx")),
        table.number(row, table.column("qy")), table.number(row, table.column("qz")));
    if (std::abs(q.norm() - 1.0) > 1e-4) table.fail(row, "quaternion is not a unit quaternion");
    return {q.normalized().toRotationMatrix(),
            Eigen::Vector3d(table.number(row, table.column("tx_m")),
                            table.number(row, table.column("ty_m")),
                            table.number(row, table.column("tz_m")))};
}

struct Sweep {
    std::int64_t timestamp_ns = 0;
    std::filesystem::path path;
};

// The sweeps of derived/sensors/lidar/, <timestamp_ns>.bin, in time order.
std::vector<Sweep> list_sweeps(const std::filesystem::path& input,
                               const std::filesystem::path& sweeps_folder) {
    if (!std::filesystem::is_directory(sweeps_folder)) {
        throw InputError(input, "not an Argoverse 2 log folder: no derived/sensors/lidar/");
    }
    std::vector<Sweep> sweeps;
    for (const auto& entry : std::filesystem::directory_iterator(sweeps_folder)) {
        if (entry.path().extension() != ".bin") continue;
        const std::string stem = entry.path().stem().string();
        char* end = nullptr;
        errno = 0;
        const long long ts = std::strtoll(stem.c_str(), &end, 10);
        if (stem.empty() || end != stem.c_str() + stem.size() || errno == ERANGE || ts < 0) {
            throw InputError(entry.path(), "sweep file name is not a timestamp in ns");
        }
        sweeps.push_back({ts, entry.path()});
    }
    if (sweeps.empty()) throw InputError(sweeps_folder, "no <timestamp_ns>.bin sweeps");
    std::sort(sweeps.begin(), sweeps.end(),
              [](const Sweep& a, const Sweep& b) { return a.timestamp_ns < b.timestamp_ns; });
    return sweeps;
}

// up_lidar and down_lidar from the calibration's egovehicle_SE3_sensor.csv.
std::vector<core::LidarSensor> read_lidars(const std::filesystem::path& derived) {
    std::vector<core::LidarSensor> lidars;
    const CsvTable sensors(derived / "calibration" / "egovehicle_SE3_sensor.csv");
    for (const char* lidar : {"up_lidar", "down_lidar"}) {
        bool found = false;
        for (std::size_t r = 0; r < sensors.size(); ++r) {
            if (sensors.text(r, sensors.column("sensor_name")) == lidar) {
                // Both are Velodyne VLP-32C (the dataset's paper, Wilson et al. 2021, 3.1).
                lidars.push_back({lidar, row_pose(sensors, r), vlp32c_beam_elevations_deg()});
                found = true;
            }
        }
        if (!found) throw InputError(sensors.path(), std::string("no row for ") + lidar);
    }
    return lidars;
}

// Each sweep's ego pose: the nearest row of city_SE3_egovehicle.csv, within 5 ms.
std::vector<core::FramePose> match_poses(const std::filesystem::path& derived,
                                         const std::vector<Sweep>& sweeps) {
    const CsvTable poses_table(derived / "city_SE3_egovehicle.csv");
    const std::size_t pose_ts = poses_table.column("timestamp_ns");
    std::vector<core::FramePose> poses;
    for (std::size_t f = 0; f < sweeps.size(); ++f) {
        std::size_t best = poses_table.size();
        std::int64_t best_dt = kPoseToleranceNs + 1;
        for (std::size_t r = 0; r < poses_table.size(); ++r) {
            // Both timestamps non-negative: their difference cannot overflow (fuzz_av2_tables).
            const std::int64_t pose_ns = poses_table.integer(r, pose_ts);
            if (pose_ns < 0) poses_table.fail(r, "timestamp_ns must not be negative");
            const std::int64_t dt = std::llabs(pose_ns - sweeps[f].timestamp_ns);
            if (dt < best_dt) {
                best_dt = dt;
                best = r;
            }
        }
        if (best == poses_table.size()) {
            throw InputError(poses_table.path(), "no ego pose within 5 ms of sweep " +
                                                     std::to_string(sweeps[f].timestamp_ns));
        }
        poses.push_back(
            {f, static_cast<double>(sweeps[f].timestamp_ns) * 1e-9, row_pose(poses_table, best)});
    }
    return poses;
}

// The tracks by uuid, each sweep's boxes (for the point labels), and the motion states.
struct Cuboids {
    std::vector<core::Track> tracks;
    std::vector<std::vector<LabelBox>> frame_boxes;
};

// Cuboids at each sweep's timestamp: centre and object->ego rotation in the egovehicle frame
// (x forward, y left, z up: zopp's vehicle frame), centre at the box centre.
Cuboids read_cuboids(const std::filesystem::path& derived,
                     const std::vector<Sweep>& sweeps,
                     const std::vector<core::FramePose>& poses) {
    const CsvTable cuboids(derived / "annotations.csv");
    const std::size_t c_ts = cuboids.column("timestamp_ns");
    std::map<std::int64_t, std::size_t> frame_of_ts;
    for (std::size_t f = 0; f < sweeps.size(); ++f)
        frame_of_ts[sweeps[f].timestamp_ns] = f;
    Cuboids out;
    std::vector<core::Track>& tracks = out.tracks;
    std::vector<std::vector<LabelBox>>& frame_boxes = out.frame_boxes;
    frame_boxes.resize(sweeps.size());
    std::map<std::string, std::size_t> track_of_uuid;
    std::vector<Eigen::Vector3d> first_world;
    std::vector<double> first_time;
    std::vector<double> max_speed;
    for (std::size_t r = 0; r < cuboids.size(); ++r) {
        const auto frame = frame_of_ts.find(cuboids.integer(r, c_ts));
        if (frame == frame_of_ts.end()) continue;  // labels of the log's other sweeps
        const std::string category = cuboids.text(r, cuboids.column("category"));
        const std::optional<core::ClassId> class_id = class_of_category(category);
        if (!class_id) continue;
        const core::SE3 pose = row_pose(cuboids, r);
        core::TrackBox box;
        box.frame = frame->second;
        box.box.center = pose.translation();
        box.box.size = {cuboids.number(r, cuboids.column("length_m")),
                        cuboids.number(r, cuboids.column("width_m")),
                        cuboids.number(r, cuboids.column("height_m"))};
        box.box.heading_rad = pose.yaw_rad();
        if (!(box.box.size.minCoeff() > 0.0)) cuboids.fail(r, "box size must be positive");
        box.num_points = static_cast<std::uint32_t>(
            std::max<std::int64_t>(0, cuboids.integer(r, cuboids.column("num_interior_pts"))));
        const std::string uuid = cuboids.text(r, cuboids.column("track_uuid"));
        auto [it, inserted] = track_of_uuid.emplace(uuid, tracks.size());
        const Eigen::Vector3d world = poses[frame->second].T_world_vehicle * box.box.center;
        if (inserted) {
            core::Track track;
            track.id = static_cast<std::uint32_t>(tracks.size() + 1);
            track.class_id = *class_id;
            tracks.push_back(track);
            first_world.push_back(world);
            first_time.push_back(poses[frame->second].timestamp_s);
            max_speed.push_back(0.0);
        }
        frame_boxes[frame->second].push_back({box.box, *class_id, tracks[it->second].id});
        tracks[it->second].boxes.push_back(box);
        const double dt = poses[frame->second].timestamp_s - first_time[it->second];
        if (dt > 0.0) {
            max_speed[it->second] = std::max(
                max_speed[it->second], (world - first_world[it->second]).head<2>().norm() / dt);
        }
    }
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        std::sort(
            tracks[i].boxes.begin(), tracks[i].boxes.end(),
            [](const core::TrackBox& a, const core::TrackBox& b) { return a.frame < b.frame; });
        tracks[i].motion = max_speed[i] > kDynamicSpeedMps ? core::MotionState::kDynamic
                                                           : core::MotionState::kStatic;
    }
    return out;
}

// A sweep's points (already in the egovehicle frame) split by laser into the two LiDARs, and
// their labels from the cuboids (AV2 has no human per-point labels).
void write_sweep(const std::filesystem::path& out,
                 const Sweep& sweep,
                 std::size_t f,
                 const core::SequenceInfo& info,
                 const std::vector<LabelBox>& boxes) {
    const std::vector<std::uint8_t> raw = read_file_bytes(sweep.path);
    if (raw.empty() || raw.size() % kRecordBytes != 0) {
        throw InputError(sweep.path, "expected 20-byte point records");
    }
    // Points are already in the egovehicle frame; split by laser into the two LiDARs.
    std::array<core::PointCloud, 2> clouds;
    for (std::size_t offset = 0; offset < raw.size(); offset += kRecordBytes) {
        float xyz[3];
        std::memcpy(xyz, raw.data() + offset, sizeof(xyz));
        const std::uint8_t intensity = raw[offset + 12];
        const std::uint8_t laser = raw[offset + 13];
        if (laser >= 2 * kLasersPerLidar) {
            throw InputError(sweep.path, "point " + std::to_string(offset / kRecordBytes) +
                                             ": laser_number " + std::to_string(laser) +
                                             " is not 0..63");
        }
        clouds[laser < kLasersPerLidar ? 0 : 1].points.push_back(
            {xyz[0], xyz[1], xyz[2], static_cast<float>(intensity)});
    }
    std::vector<core::PointLabel> labels;
    for (std::size_t l = 0; l < 2; ++l) {
        if (clouds[l].empty()) {
            throw InputError(sweep.path, "no points of " + info.lidars[l].name);
        }
        if (core::first_non_finite(clouds[l].points) != clouds[l].size()) {
            throw InputError(sweep.path, "a point is not finite");
        }
        write_lidar_file(lidar_file(out, f, info.lidars[l].name), clouds[l]);
        // Per-point labels from the cuboids (AV2 has no human per-point labels).
        append_labels_from_boxes(clouds[l], boxes, labels);
    }
    write_point_labels(out / "gt" / "points" / (frame_stem(f) + ".bin"), labels);
}

}  // namespace

std::optional<core::ClassId> class_of_category(std::string_view c) {
    using core::ClassId;
    if (c == "REGULAR_VEHICLE") return ClassId::kCar;
    if (c == "BOX_TRUCK" || c == "TRUCK" || c == "TRUCK_CAB") return ClassId::kTruck;
    if (c == "BUS" || c == "SCHOOL_BUS" || c == "ARTICULATED_BUS") return ClassId::kBus;
    if (c == "LARGE_VEHICLE" || c == "VEHICULAR_TRAILER" || c == "MESSAGE_BOARD_TRAILER" ||
        c == "TRAFFIC_LIGHT_TRAILER" || c == "RAILED_VEHICLE") {
        return ClassId::kOtherVehicle;
    }
    if (c == "PEDESTRIAN" || c == "OFFICIAL_SIGNALER") return ClassId::kPedestrian;
    if (c == "BICYCLIST" || c == "WHEELED_RIDER") return ClassId::kBicyclist;
    if (c == "MOTORCYCLIST") return ClassId::kMotorcyclist;
    if (c == "BICYCLE") return ClassId::kBicycle;
    if (c == "MOTORCYCLE") return ClassId::kMotorcycle;
    if (c == "SIGN" || c == "STOP_SIGN" || c == "MOBILE_PEDESTRIAN_CROSSING_SIGN") {
        return ClassId::kSign;
    }
    if (c == "CONSTRUCTION_CONE" || c == "CONSTRUCTION_BARREL") return ClassId::kConstructionCone;
    if (c == "BOLLARD") return ClassId::kPole;
    return std::nullopt;  // ANIMAL, DOG, STROLLER, WHEELCHAIR, WHEELED_DEVICE
}

void convert_av2(const std::filesystem::path& input,
                 const std::filesystem::path& out,
                 const ConvertProgress& progress) {
    const std::filesystem::path derived = input / "derived";
    const std::filesystem::path sweeps_folder = derived / "sensors" / "lidar";
    const std::vector<Sweep> sweeps = list_sweeps(input, sweeps_folder);
    core::SequenceInfo info;
    info.name = "av2-" + input.filename().string();
    info.frame_count = sweeps.size();
    info.frame_rate_hz = 10.0;
    info.lidars = read_lidars(derived);
    const std::vector<core::FramePose> poses = match_poses(derived, sweeps);
    const Cuboids cuboids = read_cuboids(derived, sweeps, poses);
    for (std::size_t f = 0; f < sweeps.size(); ++f) {
        write_sweep(out, sweeps[f], f, info, cuboids.frame_boxes[f]);
        report(progress, static_cast<double>(f + 1) / static_cast<double>(sweeps.size()));
    }
    write_sequence_info(out, info, kPointLabelsFromBoxes);
    write_poses(out, poses);
    write_boxes(out / "gt" / "boxes.json", cuboids.tracks);
}

}  // namespace zopp::io::av2
