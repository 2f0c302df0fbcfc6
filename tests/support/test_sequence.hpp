// SPDX-License-Identifier: MIT
// A small, fully valid sequence for tests: one LiDAR, two cameras (one distorted), a few frames
// of deterministic points and gradient images, a straight drive at 10 Hz.
#pragma once

#include <filesystem>
#include <vector>

#include "zopp/core/sequence.hpp"

namespace zopp::test {

[[nodiscard]] core::SequenceInfo test_sequence_info(std::size_t frame_count = 3);
[[nodiscard]] std::vector<core::FramePose> test_poses(std::size_t frame_count);
[[nodiscard]] core::Frame test_frame(const core::SequenceInfo& info, std::size_t index);

/// Writes sequence.json, poses.json and every frame into folder.
void write_test_sequence(const std::filesystem::path& folder, std::size_t frame_count = 3);

}  // namespace zopp::test

namespace zopp::test {

/// Adds gt/ to a test sequence: boxes.json (a moving car with many points, a static
/// pedestrian, a car without LiDAR points), points/ (per-point labels) and occupancy/ (a small
/// labelled grid with flow).
void write_test_ground_truth(const std::filesystem::path& folder, std::size_t frame_count = 3);

}  // namespace zopp::test
