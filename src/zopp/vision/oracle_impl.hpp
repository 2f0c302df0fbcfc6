// SPDX-License-Identifier: MIT
// The oracle's private parts, shared by its steps (oracle_track.cpp: what each frame shows and
// the tracker over time; oracle_render.cpp: one frame's masks; oracle_table.cpp: the track
// table with its embeddings; oracle.cpp: CameraOracle and emulate_camera that run them).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "zopp/vision/oracle.hpp"

namespace zopp::vision::oracle_detail {

using core::ClassId;

// Purposes of the random draws (one hash coordinate), so that no two draws share a hash.
enum Draw : std::uint64_t {
    kDetect = 1,
    kLose,
    kSwitch,
    kGrow,
    kFlip,
    kNeighbour,
    kConfuse,
    kConfuseWhich,
    kProto,
    kObject,
    kTrack,
};

struct ObjectStats {
    std::uint32_t id = 0;
    int min_y = 0;
    int max_y = 0;
    int area = 0;
    [[nodiscard]] int height() const { return max_y - min_y + 1; }
};

/// Per frame, the objects the truth shows and their extent.
[[nodiscard]] std::vector<ObjectStats> frame_stats(const core::Image16& mask);

[[nodiscard]] inline double smoothstep(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

/// The similar-class groups; group 0 is empty (no group).
[[nodiscard]] const std::array<std::vector<ClassId>, 4>& similar_groups();

struct TrackInfo {
    std::uint32_t object = 0;
    ClassId object_class = ClassId::kUnlabeled;
    ClassId class_id = ClassId::kUnlabeled;
    double score = 1.0;
};

// Object id -> track id of one frame, sorted by object id.
using FrameAssignment = std::vector<std::pair<std::uint32_t, std::uint16_t>>;

[[nodiscard]] inline std::uint16_t lookup(const FrameAssignment& assignment, std::uint32_t object) {
    const auto it = std::lower_bound(assignment.begin(), assignment.end(), object,
                                     [](const std::pair<std::uint32_t, std::uint16_t>& a,
                                        std::uint32_t o) { return a.first < o; });
    return it != assignment.end() && it->first == object ? it->second : 0;
}

}  // namespace zopp::vision::oracle_detail

namespace zopp::vision {

struct CameraOracle::Impl {
    OracleConfig config;
    std::uint64_t seed = 0;
    std::uint64_t cam = 0;
    std::vector<std::pair<std::uint32_t, core::ClassId>> classes;  ///< sorted by id
    std::array<int, core::kNumClasses> prompt_of{};  ///< first prompt of each class, -1: none
    std::vector<std::vector<oracle_detail::ObjectStats>> stats;  ///< per frame (step 1)
    std::vector<std::array<int, 2>> sizes;  ///< per frame: width, height (-1: unseen)
    int width = 0;
    int height = 0;
    std::vector<oracle_detail::TrackInfo> tracks =
        std::vector<oracle_detail::TrackInfo>(1);  ///< index = track id; 0 unused
    std::vector<oracle_detail::FrameAssignment> assignment;
    std::size_t id_switches = 0;
    bool tracked = false;

    core::ClassId class_of(std::uint32_t id) const {
        const auto it = std::lower_bound(classes.begin(), classes.end(), id,
                                         [](const std::pair<std::uint32_t, core::ClassId>& a,
                                            std::uint32_t o) { return a.first < o; });
        return it != classes.end() && it->first == id ? it->second : core::ClassId::kUnlabeled;
    }
    std::uint16_t new_track(std::uint32_t object, core::ClassId object_class, double s);
    void track();
    void render(std::size_t f,
                const core::Image16& gt,
                const core::Image8* gt_sem,
                core::Image16& out,
                core::Image8* out_sem) const;
    std::vector<core::MaskTrack> table(std::size_t& confused) const;
    struct FrameRender;  ///< one frame's rendering context (oracle_render.cpp)
};

}  // namespace zopp::vision
