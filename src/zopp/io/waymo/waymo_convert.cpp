// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_convert.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <google/protobuf/io/gzip_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "zopp/core/angle.hpp"
#include "zopp/core/labels.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/io/waymo/range_image.hpp"
#include "zopp/io/waymo/tfrecord.hpp"
#include "zopp/io/waymo/waymo_frame.pb.h"

namespace zopp::io::waymo {
namespace {

namespace wire = zopp::waymo_wire;

// CameraName.Name and LaserName.Name of dataset.proto.
std::string camera_name(int id) {
    static const std::array<const char*, 9> names = {"UNKNOWN",     "FRONT",     "FRONT_LEFT",
                                                     "FRONT_RIGHT", "SIDE_LEFT", "SIDE_RIGHT",
                                                     "REAR_LEFT",   "REAR",      "REAR_RIGHT"};
    if (id >= 0 && id < static_cast<int>(names.size())) return names[static_cast<std::size_t>(id)];
    return "CAMERA_" + std::to_string(id);
}
std::string laser_name(int id) {
    static const std::array<const char*, 6> names = {"UNKNOWN",   "TOP",        "FRONT",
                                                     "SIDE_LEFT", "SIDE_RIGHT", "REAR"};
    if (id >= 0 && id < static_cast<int>(names.size())) return names[static_cast<std::size_t>(id)];
    return "LASER_" + std::to_string(id);
}

// Waymo's camera frame has x forward, y left, z up; zopp's (OpenCV) has x right, y down,
// z forward. Columns of R_waymo_opencv are the OpenCV axes in Waymo camera coordinates:
// x_cv = -y_w, y_cv = -z_w, z_cv = x_w.
const core::SE3& T_waymocam_opencv() {
    static const core::SE3 transform = [] {
        Eigen::Matrix3d rotation;
        rotation << 0, 0, 1, -1, 0, 0, 0, -1, 0;
        return core::SE3(rotation, Eigen::Vector3d::Zero());
    }();
    return transform;
}

class RecordContext {
  public:
    RecordContext(std::filesystem::path file, std::size_t record)
        : file_(std::move(file)), record_(record) {}
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(file_, "record " + std::to_string(record_) + ": " + problem);
    }
    [[nodiscard]] std::size_t record() const { return record_; }

  private:
    std::filesystem::path file_;
    std::size_t record_;
};

core::SE3 read_transform(const RecordContext& where,
                         const wire::Matrix4& matrix,
                         const std::string& field) {
    if (matrix.values_size() != 16) {
        where.fail(field + ": expected 16 numbers (4x4 row-major), got " +
                   std::to_string(matrix.values_size()));
    }
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m(r, c) = matrix.values(r * 4 + c);
    const core::RigidCheck check = core::check_rigid(m);
    if (!check.ok) where.fail(field + ": not a rigid transform");
    return core::SE3::from_matrix(m);
}

constexpr std::int64_t kMaxTensorBytes = std::int64_t{64} << 20;

RangeTensor decode_tensor(const RecordContext& where,
                          const std::string& compressed,
                          const std::string& field,
                          int min_channels) {
    // Inflated straight into the parser (protobuf's zlib stream): no intermediate buffer.
    auto owned = std::make_shared<wire::FloatTensor>();
    wire::FloatTensor& tensor = *owned;
    {
        google::protobuf::io::ArrayInputStream raw(compressed.data(),
                                                   static_cast<int>(compressed.size()));
        google::protobuf::io::GzipInputStream inflated(&raw,
                                                       google::protobuf::io::GzipInputStream::ZLIB);
        // A few KB of zlib can inflate to gigabytes: the message is read through a limit far
        // above any real range image (TOP, 64 x 2650 x 6 floats of pixel pose, is 4 MB).
        google::protobuf::io::LimitingInputStream limited(&inflated, kMaxTensorBytes);
        if (!tensor.ParseFromZeroCopyStream(&limited)) {
            if (limited.ByteCount() >= kMaxTensorBytes) {
                where.fail(field + ": inflates to more than " +
                           std::to_string(kMaxTensorBytes >> 20) +
                           " MiB, far beyond a range image");
            }
            where.fail(field + ": not a zlib-compressed MatrixFloat message");
        }
    }
    if (tensor.shape().dims_size() != 3) where.fail(field + ": expected a [H, W, C] shape");
    RangeTensor out;
    out.height = tensor.shape().dims(0);
    out.width = tensor.shape().dims(1);
    out.channels = tensor.shape().dims(2);
    if (out.height <= 0 || out.width <= 0 || out.channels < min_channels) {
        where.fail(field + ": bad shape [" + std::to_string(out.height) + ", " +
                   std::to_string(out.width) + ", " + std::to_string(out.channels) + "]");
    }
    const std::size_t expected = static_cast<std::size_t>(out.height) *
                                 static_cast<std::size_t>(out.width) *
                                 static_cast<std::size_t>(out.channels);
    if (static_cast<std::size_t>(tensor.data_size()) != expected) {
        where.fail(field + ": " + std::to_string(tensor.data_size()) + " values for the shape's " +
                   std::to_string(expected));
    }
    out.values = tensor.data().data();
    out.owner = std::move(owned);
    return out;
}

struct LaserCalibration {
    std::string name;
    core::SE3 T_vehicle_laser;
    std::vector<double> beam_inclinations;
    double inclination_min = 0.0;
    double inclination_max = 0.0;
};

struct Calibration {
    std::string name;
    std::vector<int> camera_ids;
    std::vector<core::CameraSensor> cameras;
    std::map<int, LaserCalibration> lasers;
};

Calibration read_calibration(const RecordContext& where, const wire::Context& context) {
    Calibration calibration;
    calibration.name = context.name();
    std::map<int, const wire::CameraCalib*> by_id;
    for (const wire::CameraCalib& camera : context.camera_calibrations()) {
        if (!by_id.emplace(camera.camera(), &camera).second) {
            where.fail("context.camera_calibrations: camera " + camera_name(camera.camera()) +
                       " calibrated twice");
        }
    }
    for (const auto& [id, camera] : by_id) {
        const std::string field = "context.camera_calibrations[" + camera_name(id) + "]";
        if (camera->intrinsic_size() != 9) {
            where.fail(field + ".intrinsic: expected 9 numbers, got " +
                       std::to_string(camera->intrinsic_size()));
        }
        if (camera->width() <= 0 || camera->height() <= 0) where.fail(field + ": no image size");
        const auto& k = camera->intrinsic();
        if (!(k[0] > 0.0 && k[1] > 0.0))
            where.fail(field + ".intrinsic: focal lengths not positive");
        core::Distortion distortion;
        distortion.model = core::DistortionModel::kRadialTangential;
        distortion.k1 = k[4];
        distortion.k2 = k[5];
        distortion.p1 = k[6];
        distortion.p2 = k[7];
        distortion.k3 = k[8];
        const core::SE3 T_vehicle_waymocam =
            read_transform(where, camera->extrinsic(), field + ".extrinsic");
        calibration.camera_ids.push_back(id);
        calibration.cameras.push_back({camera_name(id),
                                       core::PinholeCamera(camera->width(), camera->height(),
                                                           {k[0], k[1], k[2], k[3]}, distortion),
                                       T_vehicle_waymocam * T_waymocam_opencv()});
    }
    for (const wire::LaserCalib& laser : context.laser_calibrations()) {
        const std::string field = "context.laser_calibrations[" + laser_name(laser.laser()) + "]";
        LaserCalibration out;
        out.name = laser_name(laser.laser());
        out.T_vehicle_laser = read_transform(where, laser.extrinsic(), field + ".extrinsic");
        out.beam_inclinations.assign(laser.beam_inclinations().begin(),
                                     laser.beam_inclinations().end());
        out.inclination_min = laser.beam_inclination_min();
        out.inclination_max = laser.beam_inclination_max();
        if (!calibration.lasers.emplace(laser.laser(), std::move(out)).second) {
            where.fail(field + ": laser calibrated twice");
        }
    }
    return calibration;
}

core::PointCloud laser_points(const RecordContext& where,
                              const wire::Laser& laser,
                              const LaserCalibration& calibration,
                              const core::SE3& T_world_vehicle) {
    core::PointCloud cloud;
    const std::string field = "lasers[" + calibration.name + "]";
    std::optional<RangeTensor> pixel_pose;
    if (laser.ri_return1().has_range_image_pose_compressed()) {
        pixel_pose = decode_tensor(where, laser.ri_return1().range_image_pose_compressed(),
                                   field + ".ri_return1.range_image_pose_compressed", 6);
    }
    for (int ret = 1; ret <= 2; ++ret) {
        const wire::RangeImage& image = ret == 1 ? laser.ri_return1() : laser.ri_return2();
        if (!image.has_range_image_compressed()) continue;
        const std::string image_field = field + ".ri_return" + std::to_string(ret);
        const RangeTensor tensor = decode_tensor(where, image.range_image_compressed(),
                                                 image_field + ".range_image_compressed", 2);
        if (!calibration.beam_inclinations.empty() &&
            static_cast<int>(calibration.beam_inclinations.size()) != tensor.height) {
            where.fail(image_field + ": " + std::to_string(tensor.height) +
                       " rows, the calibration has " +
                       std::to_string(calibration.beam_inclinations.size()) + " beam inclinations");
        }
        if (pixel_pose &&
            (pixel_pose->height != tensor.height || pixel_pose->width != tensor.width)) {
            where.fail(image_field + ": range image pose has another size than the range image");
        }
        const std::vector<double> inclinations =
            row_inclinations_rad(calibration.beam_inclinations, calibration.inclination_min,
                                 calibration.inclination_max, tensor.height);
        append_range_image_points(tensor, inclinations, calibration.T_vehicle_laser,
                                  pixel_pose ? &*pixel_pose : nullptr, T_world_vehicle, cloud);
    }
    return cloud;
}

constexpr double kDynamicSpeedMps = 0.5;  // a track moving faster than this at any frame is dynamic

struct TrackBuilder {
    std::map<std::string, std::size_t> index_of_id;  // Waymo string id -> tracks index
    std::vector<core::Track> tracks;
    std::vector<double> max_speed_mps;
};

void add_laser_labels(const RecordContext& where,
                      const wire::Frame& frame,
                      std::size_t frame_index,
                      TrackBuilder& builder) {
    for (int i = 0; i < frame.laser_labels_size(); ++i) {
        const wire::Label& label = frame.laser_labels(i);
        const std::string field = "laser_labels[" + std::to_string(i) + "]";
        const std::optional<core::ClassId> class_id = class_of_label_type(label.type());
        if (!class_id) continue;  // TYPE_UNKNOWN: zopp has no class for it
        const wire::Box& b = label.box();
        core::TrackBox box;
        box.frame = frame_index;
        box.box.center = {b.center_x(), b.center_y(), b.center_z()};
        box.box.size = {b.length(), b.width(), b.height()};
        // Waymo normalises headings to [-pi, pi), zopp to (-pi, pi].
        box.box.heading_rad = core::wrap_angle_rad(b.heading());
        if (!(box.box.size.minCoeff() > 0.0) || !box.box.center.allFinite() ||
            !std::isfinite(box.box.heading_rad)) {
            where.fail(field + ".box: size must be positive and every value finite");
        }
        box.num_points = static_cast<std::uint32_t>(std::max(0, label.num_lidar_points_in_box()));
        // UNKNOWN (unset) counts as LEVEL_1, as in Waymo's metrics.
        box.difficulty = label.detection_difficulty_level() == 2 ? 2 : 1;
        auto [it, inserted] = builder.index_of_id.emplace(label.id(), builder.tracks.size());
        if (inserted) {
            core::Track track;
            track.id = static_cast<std::uint32_t>(builder.tracks.size() + 1);
            track.class_id = *class_id;
            builder.tracks.push_back(track);
            builder.max_speed_mps.push_back(0.0);
        }
        core::Track& track = builder.tracks[it->second];
        if (!track.boxes.empty() && track.boxes.back().frame == frame_index) {
            where.fail(field + ": object id \"" + label.id() + "\" labelled twice in one frame");
        }
        track.boxes.push_back(box);
        builder.max_speed_mps[it->second] =
            std::max(builder.max_speed_mps[it->second],
                     std::hypot(label.metadata().speed_x(), label.metadata().speed_y()));
    }
}

struct MaskTrack {
    std::uint32_t id = 0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
};

// Writes gt/masks/<CAMERA>/NNNNNN.png (uint16 instance = global id) and _semantic.png.
void write_panoptic(const RecordContext& where,
                    const std::filesystem::path& out,
                    const std::string& camera,
                    const core::CameraSensor& sensor,
                    std::size_t frame_index,
                    const wire::PanopticLabel& label,
                    std::map<std::string, std::map<std::uint32_t, core::ClassId>>& mask_tracks) {
    const std::string field = "images[" + camera + "].camera_segmentation_label";
    const std::string& png = label.panoptic_label();
    // The size from the header first: a label of another size is refused before the decoder
    // allocates whatever its header claims (2^30 pixels in a few hundred bytes).
    ImageSize header;
    try {
        header =
            read_image_size(field, {reinterpret_cast<const std::uint8_t*>(png.data()), png.size()});
    } catch (const InputError&) {
        where.fail(field + ".panoptic_label: not a 16-bit single-channel PNG");
    }
    if (header.width_px != sensor.model.width_px() ||
        header.height_px != sensor.model.height_px()) {
        where.fail(field + ".panoptic_label: " + std::to_string(header.width_px) + "x" +
                   std::to_string(header.height_px) + ", the camera is " +
                   std::to_string(sensor.model.width_px()) + "x" +
                   std::to_string(sensor.model.height_px()));
    }
    cv::Mat decoded;
    try {
        decoded = cv::imdecode(cv::_InputArray(reinterpret_cast<const std::uint8_t*>(png.data()),
                                               static_cast<int>(png.size())),
                               cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
        decoded = cv::Mat();
    }
    if (decoded.empty() || decoded.type() != CV_16UC1) {
        where.fail(field + ".panoptic_label: not a 16-bit single-channel PNG");
    }
    if (decoded.cols != sensor.model.width_px() || decoded.rows != sensor.model.height_px()) {
        where.fail(field + ".panoptic_label: " + std::to_string(decoded.cols) + "x" +
                   std::to_string(decoded.rows) + ", the camera is " +
                   std::to_string(sensor.model.width_px()) + "x" +
                   std::to_string(sensor.model.height_px()));
    }
    const int divisor = label.panoptic_label_divisor();
    if (divisor <= 0) where.fail(field + ".panoptic_label_divisor: must be positive");
    std::unordered_map<int, int> global_of_local;
    for (const auto& mapping : label.instance_id_to_global_id_mapping()) {
        global_of_local[mapping.local_instance_id()] = mapping.global_instance_id();
    }
    Image16 instances{decoded.cols, decoded.rows, {}};
    instances.pixels.resize(static_cast<std::size_t>(decoded.cols) *
                            static_cast<std::size_t>(decoded.rows));
    core::Image8 semantic{decoded.cols, decoded.rows, 1, {}};
    semantic.pixels.resize(instances.pixels.size());
    auto& tracks = mask_tracks[camera];
    std::size_t i = 0;
    for (int r = 0; r < decoded.rows; ++r) {
        const auto* row = decoded.ptr<std::uint16_t>(r);
        for (int c = 0; c < decoded.cols; ++c, ++i) {
            const int value = row[c];
            const core::ClassId class_id = class_of_camera_segmentation(value / divisor);
            semantic.pixels[i] = static_cast<std::uint8_t>(class_id);
            const int local = value % divisor;
            if (local == 0 || !core::is_thing(class_id)) continue;
            const auto global = global_of_local.find(local);
            // Without a mapping the local id is only unique within this image; skipping it keeps
            // every id in masks/ a cross-camera, cross-frame id.
            if (global == global_of_local.end() || global->second <= 0) continue;
            if (global->second > 65535) where.fail(field + ": global instance id above 65535");
            const auto id = static_cast<std::uint16_t>(global->second);
            instances.pixels[i] = id;
            tracks.emplace(id, class_id);
        }
    }
    write_png16(instance_mask_path(out / "gt" / "masks", camera, frame_index), instances);
    write_image8(semantic_mask_path(out / "gt" / "masks", camera, frame_index), semantic);
}

// The panoptic labels' instances as gt/masks/tracks.json: every id is its own global id.
core::MaskTrackTable mask_track_table(
    const core::SequenceInfo& info,
    const std::map<std::string, std::map<std::uint32_t, core::ClassId>>& tracks) {
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        const auto found = tracks.find(info.cameras[c].name);
        if (found == tracks.end()) continue;
        for (const auto& [id, class_id] : found->second) {
            core::MaskTrack track;
            track.id = static_cast<std::uint16_t>(id);  // checked <= 65535 where it was read
            track.class_id = class_id;
            track.prompt = std::string(core::class_name(class_id));
            track.global_id = id;
            table.cameras[c].push_back(std::move(track));
        }
    }
    return table;
}

// A segment file, or a folder that holds exactly one (*.tfrecord).
std::filesystem::path find_segment_file(const std::filesystem::path& input) {
    if (!std::filesystem::is_directory(input)) return input;
    std::vector<std::filesystem::path> found;
    for (const auto& entry : std::filesystem::directory_iterator(input)) {
        if (entry.path().extension() == ".tfrecord") found.push_back(entry.path());
    }
    if (found.size() != 1) {
        throw InputError(input, "expected one .tfrecord segment file in the folder, found " +
                                    std::to_string(found.size()) +
                                    " (convert each segment to its own sequence)");
    }
    return found[0];
}

}  // namespace

std::optional<core::ClassId> class_of_label_type(int type) {
    switch (type) {
        case 1:
            return core::ClassId::kCar;  // TYPE_VEHICLE: every vehicle; zopp's "vehicle" group
        case 2:
            return core::ClassId::kPedestrian;
        case 3:
            return core::ClassId::kSign;
        case 4:
            return core::ClassId::kBicyclist;  // TYPE_CYCLIST: rider and bicycle
        default:
            return std::nullopt;
    }
}

core::ClassId class_of_camera_segmentation(int type) {
    using core::ClassId;
    // camera_segmentation.proto CameraSegmentation.Type, 0..28.
    static const std::array<ClassId, 29> table = {
        ClassId::kUnlabeled,         // 0 UNDEFINED
        ClassId::kUnlabeled,         // 1 EGO_VEHICLE
        ClassId::kCar,               // 2 CAR
        ClassId::kTruck,             // 3 TRUCK
        ClassId::kBus,               // 4 BUS
        ClassId::kOtherVehicle,      // 5 OTHER_LARGE_VEHICLE
        ClassId::kBicycle,           // 6 BICYCLE (no rider)
        ClassId::kMotorcycle,        // 7 MOTORCYCLE (no rider)
        ClassId::kOtherVehicle,      // 8 TRAILER
        ClassId::kPedestrian,        // 9 PEDESTRIAN
        ClassId::kBicyclist,         // 10 CYCLIST
        ClassId::kMotorcyclist,      // 11 MOTORCYCLIST
        ClassId::kUnlabeled,         // 12 BIRD
        ClassId::kUnlabeled,         // 13 GROUND_ANIMAL
        ClassId::kConstructionCone,  // 14 CONSTRUCTION_CONE_POLE
        ClassId::kPole,              // 15 POLE
        ClassId::kUnlabeled,         // 16 PEDESTRIAN_OBJECT
        ClassId::kSign,              // 17 SIGN
        ClassId::kTrafficLight,      // 18 TRAFFIC_LIGHT
        ClassId::kBuilding,          // 19 BUILDING
        ClassId::kRoad,              // 20 ROAD
        ClassId::kLaneMarker,        // 21 LANE_MARKER
        ClassId::kRoad,              // 22 ROAD_MARKER (3D segmentation counts them as road)
        ClassId::kSidewalk,          // 23 SIDEWALK (curbs included)
        ClassId::kVegetation,        // 24 VEGETATION (trunks included)
        ClassId::kUnlabeled,         // 25 SKY
        ClassId::kOtherGround,       // 26 GROUND
        ClassId::kUnlabeled,         // 27 DYNAMIC
        ClassId::kUnlabeled,         // 28 STATIC
    };
    if (type < 0 || type >= static_cast<int>(table.size())) return ClassId::kUnlabeled;
    return table[static_cast<std::size_t>(type)];
}

void convert_waymo(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress) {
    const std::filesystem::path tfrecord = find_segment_file(input);
    TfRecordReader reader(tfrecord);
    std::vector<std::uint8_t> record;

    core::SequenceInfo info;
    Calibration calibration;
    std::vector<int> laser_ids;  // the lasers written, in sequence.json order
    std::vector<core::FramePose> poses;
    TrackBuilder tracks;
    std::map<std::string, std::map<std::uint32_t, core::ClassId>> mask_tracks;
    wire::Frame frame;
    while (reader.next(record)) {
        const std::size_t index = reader.records_read() - 1;
        const RecordContext where(tfrecord, index);
        if (!frame.ParseFromArray(record.data(), static_cast<int>(record.size()))) {
            where.fail("not a Waymo Frame message");
        }
        if (index == 0) {
            calibration = read_calibration(where, frame.context());
            info.name = calibration.name.empty() ? tfrecord.stem().string() : calibration.name;
            info.cameras = calibration.cameras;
            // A laser is a sequence LiDAR if the first frame has returns for it (the public
            // sample, pvps_data_one_frame, has calibrations but no range images: no LiDARs).
            for (const wire::Laser& laser : frame.lasers()) {
                if (laser.ri_return1().has_range_image_compressed()) {
                    const auto calib = calibration.lasers.find(laser.laser());
                    if (calib == calibration.lasers.end()) {
                        where.fail("lasers: " + laser_name(laser.laser()) + " has no calibration");
                    }
                    laser_ids.push_back(laser.laser());
                }
            }
            // sequence.json lists the LiDARs in LaserName order (TOP first).
            std::sort(laser_ids.begin(), laser_ids.end());
            info.lidars.clear();
            for (const int id : laser_ids) {
                info.lidars.push_back(
                    {calibration.lasers.at(id).name, calibration.lasers.at(id).T_vehicle_laser});
            }
        } else if (frame.context().name() != calibration.name) {
            where.fail("context.name \"" + frame.context().name() +
                       "\" differs from the first frame's: one file must hold one segment");
        }
        core::FramePose pose;
        pose.index = index;
        pose.timestamp_s = static_cast<double>(frame.timestamp_micros()) * 1e-6;
        if (!frame.has_pose()) where.fail("pose: missing");
        pose.T_world_vehicle = read_transform(where, frame.pose(), "pose");
        if (!poses.empty() && !(pose.timestamp_s > poses.back().timestamp_s)) {
            where.fail("timestamp_micros: not after the previous frame's");
        }
        poses.push_back(pose);

        const std::filesystem::path folder = frame_folder(out, index);
        std::filesystem::create_directories(folder);
        for (const int id : laser_ids) {
            const wire::Laser* laser = nullptr;
            for (const wire::Laser& candidate : frame.lasers()) {
                if (candidate.laser() == id) laser = &candidate;
            }
            if (laser == nullptr || !laser->ri_return1().has_range_image_compressed()) {
                where.fail("lasers: no range image for " + laser_name(id) +
                           ", which the first frame has");
            }
            const core::PointCloud cloud =
                laser_points(where, *laser, calibration.lasers.at(id), pose.T_world_vehicle);
            if (cloud.empty()) where.fail("lasers[" + laser_name(id) + "]: no returns");
            write_lidar_file(lidar_file(out, index, laser_name(id)), cloud);
        }
        for (std::size_t c = 0; c < calibration.camera_ids.size(); ++c) {
            const int id = calibration.camera_ids[c];
            const wire::CameraImage* image = nullptr;
            for (const wire::CameraImage& candidate : frame.images()) {
                if (candidate.camera() == id) image = &candidate;
            }
            const std::string name = camera_name(id);
            if (image == nullptr || image->image().empty()) {
                where.fail("images: no image for camera " + name);
            }
            const std::string& jpeg = image->image();
            if (jpeg.size() < 3 || static_cast<std::uint8_t>(jpeg[0]) != 0xFF ||
                static_cast<std::uint8_t>(jpeg[1]) != 0xD8) {
                where.fail("images[" + name + "].image: not a JPEG");
            }
            // The JPEG is copied byte for byte: re-encoding would lose quality for nothing.
            write_file_atomic(folder / (name + ".jpg"),
                              {reinterpret_cast<const std::uint8_t*>(jpeg.data()), jpeg.size()});
            if (image->has_camera_segmentation_label() &&
                !image->camera_segmentation_label().panoptic_label().empty()) {
                write_panoptic(where, out, name, calibration.cameras[c], index,
                               image->camera_segmentation_label(), mask_tracks);
            }
        }
        add_laser_labels(where, frame, index, tracks);
        report(progress, reader.fraction_read());
    }
    for (std::size_t i = 0; i < tracks.tracks.size(); ++i) {
        tracks.tracks[i].motion = tracks.max_speed_mps[i] > kDynamicSpeedMps
                                      ? core::MotionState::kDynamic
                                      : core::MotionState::kStatic;
    }
    if (reader.records_read() == 0) throw InputError(tfrecord, "holds no records");
    info.frame_count = reader.records_read();
    info.frame_rate_hz = 10.0;  // Waymo's LiDAR rate
    write_sequence_info(out, info);
    write_poses(out, poses);
    if (!tracks.tracks.empty()) write_boxes(out / "gt" / "boxes.json", tracks.tracks);
    if (!mask_tracks.empty()) {
        write_mask_tracks(out / "gt" / "masks" / "tracks.json", info,
                          mask_track_table(info, mask_tracks));
    }
}

}  // namespace zopp::io::waymo
