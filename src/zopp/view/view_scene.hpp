// SPDX-License-Identifier: MIT
// What `zopp view` embeds in its HTML file (docs/viewer.md): per frame the ego pose, a
// downsampled LiDAR sweep with its labels, the boxes with their projections into each camera,
// and the camera images (masks blended in); per track its class, motion state and source.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/se3.hpp"

namespace zopp::view {

/// The caps that keep a 200-frame view small enough to open in seconds (docs/viewer.md).
struct ViewConfig {
    std::size_t max_points_per_frame = 20000;  ///< LiDAR points kept per frame (evenly spaced)
    int image_width_px = 480;                  ///< camera images are scaled down to this width
    int jpeg_quality = 70;                     ///< of the embedded camera images
    double mask_alpha = 0.45;                  ///< opacity of the blended instance masks
};

/// One track of the run or of the ground truth.
struct ViewTrack {
    std::uint32_t id = 0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    core::MotionState motion = core::MotionState::kStatic;
    bool truth = false;  ///< from SEQUENCE/gt rather than the run
};

/// A box in one frame, with its outline projected into every camera.
struct ViewBox {
    std::size_t track = 0;  ///< index into ViewScene::tracks
    core::TrackBox box;     ///< vehicle frame of its frame
    /// Per camera: the projected edges as pixel segments x0,y0,x1,y1,... in whole pixels of the
    /// embedded image; empty where the box is not in that camera's image.
    std::vector<std::vector<std::int16_t>> camera_segments;
};

/// Points packed for the browser (pack_points): 10 bytes a point, little-endian.
struct PackedPoints {
    std::size_t count = 0;  ///< points kept
    std::size_t total = 0;  ///< points in the sweep
    std::vector<std::uint8_t> bytes;
};

struct ViewFrame {
    std::size_t index = 0;  ///< the sequence's frame index
    double timestamp_s = 0.0;
    core::SE3 T_world_vehicle;
    PackedPoints points;
    std::vector<ViewBox> boxes;
    /// Per camera: the JPEG bytes of the image with the masks blended in (empty: none).
    std::vector<std::vector<std::uint8_t>> camera_jpeg;
};

struct ViewCamera {
    std::string name;
    int width_px = 0;  ///< of the embedded image
    int height_px = 0;
};

struct ViewScene {
    std::string sequence_name;
    std::string run_name;  ///< empty: the truth alone
    double frame_rate_hz = 10.0;
    std::string label_source;      ///< whose per-point labels colour the points: "run", "truth", ""
    double intensity_scale = 1.0;  ///< intensity -> [0, 1] factor used by pack_points
    ViewConfig config;
    std::vector<ViewCamera> cameras;
    std::vector<ViewTrack> tracks;
    std::vector<ViewFrame> frames;
};

}  // namespace zopp::view
