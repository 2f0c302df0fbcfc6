// SPDX-License-Identifier: MIT
// The check `zopp run` makes before its first stage (docs/cli.md, --no-precheck): every sensor
// file of every frame exists and has the right size, so that a bad file deep in a long log is
// reported in a second, not after minutes of work. Cheap on purpose: LiDAR files by their size
// alone, images by their header alone (read_image_size); point values are checked when read.
#pragma once

#include <cstddef>

#include "zopp/io/sequence_io.hpp"

namespace zopp::io {

struct PrecheckReport {
    std::size_t lidar_files = 0;
    std::size_t image_files = 0;
};

/// Checks every frame's LiDAR files (present, a whole non-zero number of 16-byte records) and
/// camera images (present, a PNG or JPEG header of the calibrated size), frame by frame. Throws
/// InputError for the first bad file (lowest frame, sensors in sequence.json order), with the
/// message the reader would give.
[[nodiscard]] PrecheckReport precheck_sequence(const SequenceReader& sequence);

}  // namespace zopp::io
