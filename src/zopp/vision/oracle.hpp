// SPDX-License-Identifier: MIT
// The oracle 2D backend (paper section 3.1.1 emulated): from a sequence's ground-truth masks,
// produce what a SAM-Track run (Grounding-DINO + SAM + DeAOT, per camera, with text prompts)
// would have produced: per-camera track ids that mean nothing across cameras, objects missed
// when small or far, boundary errors, id switches, confusions among similar classes, and a
// noisy appearance embedding per track. Deterministic given the seed, whatever the thread count:
// every random draw is a hash of (seed, camera, frame, object or pixel), never a shared stream.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zopp/core/image.hpp"
#include "zopp/core/mask_tracks.hpp"
#include "zopp/core/taxonomy.hpp"

namespace zopp::vision {

/// The parameters of one noise profile (docs/vision.md lists the three built-in ones).
struct NoiseProfile {
    // Detection (Grounding-DINO at SAM-Track's keyframes): an object is found at a keyframe with
    // probability detect_max * smoothstep((h - min_height) / (full_height - min_height)), h = its
    // mask's height as a fraction of the image height (so a profile means the same at any camera
    // resolution: 0.025 is 32 px of a 1280 px Waymo image, 5 px of synth's 200 px); never if its
    // mask covers less than min_area of the image (SAM-Track's min_area 200 px of 1920 x 1280).
    double min_height = 0.01;
    double full_height = 0.10;
    double detect_max = 0.97;
    double min_area = 8e-5;
    /// SAM-Track runs the detector every sam_gap frames (model_args.py: sam_gap 10); in between,
    /// DeAOT only propagates the objects it already has, so new objects wait for a keyframe.
    int sam_gap_frames = 5;
    /// Per frame, a tracked object is lost with probability lose_small * (1 - s(h)) (s: the
    /// detection smoothstep above), plus lose_base. A lost object comes back (if at all) at a later
    /// keyframe with a new id: SAM-Track has no re-identification.
    double lose_small = 0.05;
    double lose_base = 0.002;
    /// DeAOT's memory: an object hidden (occluded, out of view) for more than this many frames
    /// is not picked up again by its old id.
    int memory_frames = 2;
    /// Per tracked frame, probability that DeAOT's id jumps to a new id (an id switch).
    double id_switch = 0.006;
    // Boundary errors: per pixel on a label boundary, probability it takes the neighbour's label;
    // per instance and frame, probability the mask is grown (bleeds into the background) or
    // shrunk by one pixel.
    double boundary_flip = 0.25;
    double dilate = 0.3;
    double erode = 0.3;
    /// Per track, probability its class is another of its similar-class group (truck / bus /
    /// other_vehicle, bicycle / motorcycle, bicyclist / motorcyclist).
    double class_confusion = 0.08;
    // Appearance embeddings (the visual features of Grounding-DINO and DeAOT the paper compares):
    // unit vectors; two objects of the same class have expected cosine class_share, two tracks of
    // the same object 1 / (1 + track_noise^2) roughly.
    int embedding_dim = 32;
    double class_share = 0.75;
    double track_noise = 0.45;
};

/// The built-in profiles: "ideal" (masks exactly the truth, one track per object per camera,
/// embeddings that identify the object), "samtrack" (the default: a realistic foundation-model
/// run) and "harsh". Empty for another name.
[[nodiscard]] std::optional<NoiseProfile> builtin_profile(std::string_view name);
/// The names of the built-in profiles, in that order.
[[nodiscard]] std::span<const std::string_view> builtin_profile_names();

/// A text prompt and the class it finds (config `prompts:`).
struct Prompt {
    std::string text;
    core::ClassId class_id = core::ClassId::kUnlabeled;
};

/// The default prompts: every class of the taxonomy, its name with spaces ("traffic light").
[[nodiscard]] std::vector<Prompt> default_prompts();

struct OracleConfig {
    NoiseProfile noise;  ///< builtin_profile("samtrack") by default
    std::uint64_t seed = 1;
    /// Only classes some prompt finds are output (the interactive grounding mode of the paper is a
    /// single prompt); a track's prompt is the first prompt of its class.
    std::vector<Prompt> prompts = default_prompts();
};

/// One camera's ground truth over the sequence: per frame the instance mask (pixel = global
/// object id) and the semantic mask (one channel, class ids; may be empty).
struct CameraTruth {
    std::span<const core::Image16> instance;
    std::span<const core::Image8> semantic;
    /// The class of every ground-truth object id (class_of(id)); kUnlabeled for unknown ids.
    std::vector<std::pair<std::uint32_t, core::ClassId>> classes;  ///< sorted by id
};

struct CameraOracleResult {
    std::vector<core::Image16> instance;  ///< per frame, pixel = this camera's track id
    std::vector<core::Image8> semantic;   ///< per frame (empty where the truth had none)
    std::vector<core::MaskTrack> tracks;  ///< sorted by id, global_id 0, with embeddings
    std::size_t id_switches = 0;          ///< new ids given to an object while it was tracked
    std::size_t confused_tracks = 0;      ///< tracks whose class is not their object's
};

/// emulate_camera in steps, for a caller that streams the frames from disk (memory: objects,
/// not pixels, whatever the sequence's length): observe() every frame (any order, in parallel
/// for distinct frames), track() once, then render() any frame and table(). The same results
/// as emulate_camera, which runs these steps.
class CameraOracle {
  public:
    /// classes: as CameraTruth::classes. frames: the sequence's length.
    CameraOracle(const OracleConfig& config,
                 std::size_t camera_index,
                 std::size_t frames,
                 std::vector<std::pair<std::uint32_t, core::ClassId>> classes);
    ~CameraOracle();
    CameraOracle(const CameraOracle&) = delete;
    CameraOracle& operator=(const CameraOracle&) = delete;

    /// The objects frame `frame`'s truth shows (its instance mask: pixel = global object id).
    void observe(std::size_t frame, const core::Image16& instance);
    /// The tracker over all frames. Throws std::invalid_argument if the frame sizes disagree.
    void track();
    /// Frame `frame`'s output masks from its truth (semantic: may be null or empty; then
    /// out_semantic is left as it is). Requires track(); thread-safe for distinct outputs.
    void render(std::size_t frame,
                const core::Image16& instance,
                const core::Image8* semantic,
                core::Image16& out_instance,
                core::Image8& out_semantic) const;

    struct Table {
        std::vector<core::MaskTrack> tracks;  ///< as CameraOracleResult::tracks
        std::size_t id_switches = 0;
        std::size_t confused_tracks = 0;
    };
    [[nodiscard]] Table table() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Emulates a SAM-Track run on one camera. camera_index only decorrelates the cameras' noise.
/// Throws std::invalid_argument if the frame sizes disagree.
[[nodiscard]] CameraOracleResult emulate_camera(const OracleConfig& config,
                                                std::size_t camera_index,
                                                const CameraTruth& truth);

/// The similar-class group of a thing (0 = none): 1 truck/bus/other_vehicle, 2 bicycle/
/// motorcycle, 3 bicyclist/motorcyclist. Confusions happen only within a group.
[[nodiscard]] int similar_class_group(core::ClassId id);

}  // namespace zopp::vision
