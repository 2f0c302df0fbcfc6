// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "zopp/core/sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/io/waymo/tfrecord.hpp"
#include "zopp/io/waymo/waymo_calibration.hpp"
#include "zopp/io/waymo/waymo_labels.hpp"
#include "zopp/io/waymo/waymo_lidar.hpp"
#include "zopp/io/waymo/waymo_panoptic.hpp"
#include "zopp/io/waymo/waymo_record.hpp"

namespace zopp::io::waymo {
namespace {

using namespace detail;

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

// What the records build up while the segment is read.
struct Segment {
    core::SequenceInfo info;
    Calibration calibration;
    std::vector<int> laser_ids;  // the lasers written, in sequence.json order
    std::vector<core::FramePose> poses;
    TrackBuilder tracks;
    MaskTrackClasses mask_tracks;
};

// The first frame fixes the sequence: its name, cameras and LiDARs.
// sequence.json's beam table of a laser (docs/formats.md): its calibrated beam inclinations
// (radians, ascending) in degrees. A laser calibrated only by its inclination range (the short-
// range side lasers) gets none: its rows are a resampled grid, not its beams.
std::vector<double> beam_table_deg(const std::vector<double>& inclinations_rad) {
    std::vector<double> e;
    for (const double rad : inclinations_rad)
        e.push_back(rad * 180.0 / std::numbers::pi);
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    if (!e.empty() && !(std::abs(e.front()) < 90.0 && std::abs(e.back()) < 90.0)) e.clear();
    return e;
}

void start_segment(const RecordContext& where,
                   const wire::Frame& frame,
                   const std::filesystem::path& tfrecord,
                   Segment& segment) {
    segment.calibration = read_calibration(where, frame.context());
    const Calibration& calibration = segment.calibration;
    segment.info.name = calibration.name.empty() ? tfrecord.stem().string() : calibration.name;
    segment.info.cameras = calibration.cameras;
    // A laser is a sequence LiDAR if the first frame has returns for it (the public
    // sample, pvps_data_one_frame, has calibrations but no range images: no LiDARs).
    for (const wire::Laser& laser : frame.lasers()) {
        if (laser.ri_return1().has_range_image_compressed()) {
            const auto calib = calibration.lasers.find(laser.laser());
            if (calib == calibration.lasers.end()) {
                where.fail("lasers: " + laser_name(laser.laser()) + " has no calibration");
            }
            segment.laser_ids.push_back(laser.laser());
        }
    }
    // sequence.json lists the LiDARs in LaserName order (TOP first).
    std::sort(segment.laser_ids.begin(), segment.laser_ids.end());
    segment.info.lidars.clear();
    for (const int id : segment.laser_ids) {
        const LaserCalibration& laser = calibration.lasers.at(id);
        segment.info.lidars.push_back(
            {laser.name, laser.T_vehicle_laser, beam_table_deg(laser.beam_inclinations)});
    }
}

core::FramePose read_pose(const RecordContext& where,
                          const wire::Frame& frame,
                          const std::vector<core::FramePose>& poses) {
    core::FramePose pose;
    pose.index = where.record();
    pose.timestamp_s = static_cast<double>(frame.timestamp_micros()) * 1e-6;
    if (!frame.has_pose()) where.fail("pose: missing");
    pose.T_world_vehicle = read_transform(where, frame.pose(), "pose");
    if (!poses.empty() && !(pose.timestamp_s > poses.back().timestamp_s)) {
        where.fail("timestamp_micros: not after the previous frame's");
    }
    return pose;
}

// frames/NNNNNN/lidar_<LASER>.bin for every sequence LiDAR.
void write_lasers(const RecordContext& where,
                  const wire::Frame& frame,
                  const Segment& segment,
                  const core::SE3& T_world_vehicle,
                  const std::filesystem::path& out) {
    const std::size_t index = where.record();
    for (const int id : segment.laser_ids) {
        const wire::Laser* laser = nullptr;
        for (const wire::Laser& candidate : frame.lasers()) {
            if (candidate.laser() == id) laser = &candidate;
        }
        if (laser == nullptr || !laser->ri_return1().has_range_image_compressed()) {
            where.fail("lasers: no range image for " + laser_name(id) +
                       ", which the first frame has");
        }
        const core::PointCloud cloud =
            laser_points(where, *laser, segment.calibration.lasers.at(id), T_world_vehicle);
        if (cloud.empty()) where.fail("lasers[" + laser_name(id) + "]: no returns");
        write_lidar_file(lidar_file(out, index, laser_name(id)), cloud);
    }
}

// frames/NNNNNN/<CAMERA>.jpg for every calibrated camera, and its panoptic label if any.
void write_cameras(const RecordContext& where,
                   const wire::Frame& frame,
                   const std::filesystem::path& out,
                   Segment& segment) {
    const std::size_t index = where.record();
    const std::filesystem::path folder = frame_folder(out, index);
    const Calibration& calibration = segment.calibration;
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
                           image->camera_segmentation_label(), segment.mask_tracks);
        }
    }
}

// One record: the pose, the LiDAR files, the images and the labels of one frame.
void convert_frame(const RecordContext& where,
                   const wire::Frame& frame,
                   const std::filesystem::path& tfrecord,
                   const std::filesystem::path& out,
                   Segment& segment) {
    if (where.record() == 0) {
        start_segment(where, frame, tfrecord, segment);
    } else if (frame.context().name() != segment.calibration.name) {
        where.fail("context.name \"" + frame.context().name() +
                   "\" differs from the first frame's: one file must hold one segment");
    }
    const core::FramePose pose = read_pose(where, frame, segment.poses);
    segment.poses.push_back(pose);
    std::filesystem::create_directories(frame_folder(out, where.record()));
    write_lasers(where, frame, segment, pose.T_world_vehicle, out);
    write_cameras(where, frame, out, segment);
    add_laser_labels(where, frame, where.record(), segment.tracks);
}

// sequence.json, poses.json and the ground truth gathered over the segment.
void finish_segment(const std::filesystem::path& out, std::size_t frame_count, Segment& segment) {
    set_motion_states(segment.tracks);
    segment.info.frame_count = frame_count;
    segment.info.frame_rate_hz = 10.0;  // Waymo's LiDAR rate
    write_sequence_info(out, segment.info);
    write_poses(out, segment.poses);
    if (!segment.tracks.tracks.empty())
        write_boxes(out / "gt" / "boxes.json", segment.tracks.tracks);
    if (!segment.mask_tracks.empty()) {
        write_mask_tracks(out / "gt" / "masks" / "tracks.json", segment.info,
                          mask_track_table(segment.info, segment.mask_tracks));
    }
}

}  // namespace

void convert_waymo(const std::filesystem::path& input,
                   const std::filesystem::path& out,
                   const ConvertProgress& progress) {
    const std::filesystem::path tfrecord = find_segment_file(input);
    TfRecordReader reader(tfrecord);
    std::vector<std::uint8_t> record;
    Segment segment;
    wire::Frame frame;
    while (reader.next(record)) {
        const RecordContext where(tfrecord, reader.records_read() - 1);
        if (!frame.ParseFromArray(record.data(), static_cast<int>(record.size()))) {
            where.fail("not a Waymo Frame message");
        }
        convert_frame(where, frame, tfrecord, out, segment);
        report(progress, reader.fraction_read());
    }
    if (reader.records_read() == 0) throw InputError(tfrecord, "holds no records");
    finish_segment(out, reader.records_read(), segment);
}

}  // namespace zopp::io::waymo
