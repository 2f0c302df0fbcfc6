// SPDX-License-Identifier: MIT
// The zopp-sequence/1 folder (docs/formats.md): sequence.json, poses.json,
// frames/NNNNNN/lidar_<LIDAR>.bin and frames/NNNNNN/<CAMERA>.jpg|png.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "zopp/core/sequence.hpp"

namespace zopp::io {

inline constexpr std::string_view kSequenceFormat = "zopp-sequence/1";
inline constexpr std::string_view kPosesFormat = "zopp-poses/1";

/// "000042": frame folders and per-frame files are named by six-digit index.
[[nodiscard]] std::string frame_stem(std::size_t frame);

[[nodiscard]] std::filesystem::path frame_folder(const std::filesystem::path& sequence,
                                                 std::size_t frame);
[[nodiscard]] std::filesystem::path lidar_file(const std::filesystem::path& sequence,
                                               std::size_t frame,
                                               std::string_view lidar);
/// The camera image of a frame: <CAMERA>.jpg if it exists, else <CAMERA>.png.
[[nodiscard]] std::filesystem::path camera_file(const std::filesystem::path& sequence,
                                                std::size_t frame,
                                                std::string_view camera);

/// Reads and validates sequence.json: names unique and usable as file names, sizes and focal
/// lengths positive, principal points inside the image, transforms rigid.
[[nodiscard]] core::SequenceInfo read_sequence_info(const std::filesystem::path& sequence);
/// Reads and validates poses.json against the sequence: one pose per frame, indices 0..n-1 in
/// order, timestamps strictly increasing, rigid T_world_vehicle.
[[nodiscard]] std::vector<core::FramePose> read_poses(const std::filesystem::path& sequence,
                                                      const core::SequenceInfo& info);

void write_sequence_info(const std::filesystem::path& sequence, const core::SequenceInfo& info);
void write_poses(const std::filesystem::path& sequence, const std::vector<core::FramePose>& poses);
/// Writes a frame's LiDAR files and camera images (as PNG); the frame's pose goes in poses.json.
void write_frame(const std::filesystem::path& sequence,
                 const core::SequenceInfo& info,
                 const core::Frame& frame);

/// Throws InputError naming path unless width_px x height_px is sensor's calibrated size.
void check_image_size(const std::filesystem::path& path,
                      const core::CameraSensor& sensor,
                      int width_px,
                      int height_px);

/// An opened sequence folder: metadata read and validated up front, frames read on demand.
class SequenceReader {
  public:
    /// Throws InputError if sequence.json or poses.json is missing or invalid.
    explicit SequenceReader(std::filesystem::path sequence);

    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    [[nodiscard]] const core::SequenceInfo& info() const { return info_; }
    [[nodiscard]] const std::vector<core::FramePose>& poses() const { return poses_; }
    [[nodiscard]] std::size_t frame_count() const { return info_.frame_count; }

    [[nodiscard]] core::PointCloud read_lidar(std::size_t frame, std::size_t lidar) const;
    /// Every LiDAR's points of a frame, concatenated in sequence.json's order (the order of the
    /// frame's per-point labels).
    [[nodiscard]] std::vector<core::PointXYZI> read_points(std::size_t frame) const;
    /// The image of a camera, checked against the calibrated size.
    [[nodiscard]] core::Image8 read_image(std::size_t frame, std::size_t camera) const;
    /// The same into image, reusing its pixel storage (no per-image allocation).
    void read_image(std::size_t frame, std::size_t camera, core::Image8& image) const;
    /// All LiDARs and cameras of a frame.
    [[nodiscard]] core::Frame read_frame(std::size_t frame) const;

  private:
    std::filesystem::path path_;
    core::SequenceInfo info_;
    std::vector<core::FramePose> poses_;
};

}  // namespace zopp::io
