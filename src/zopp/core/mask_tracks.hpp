// SPDX-License-Identifier: MIT
// The 2D mask-track model (docs/formats.md, masks/tracks.json): per camera, the tracks a 2D
// segment-and-track run produced. A track's id is what its pixels hold in that camera's
// masks/<CAMERA>/NNNNNN.png; ids mean nothing across cameras until association (paper 3.1.2)
// gives every track the global id of its physical object.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zopp/core/taxonomy.hpp"

namespace zopp::core {

struct MaskTrack {
    std::uint16_t id = 0;  ///< > 0, the pixel value in this camera's instance masks
    ClassId class_id = ClassId::kUnlabeled;
    std::string prompt;            ///< the text prompt that found it
    double score = 1.0;            ///< the 2D model's confidence, in [0, 1]
    std::uint32_t global_id = 0;   ///< the physical object's id over all cameras; 0 = not assigned
    std::vector<float> embedding;  ///< appearance feature (may be empty)
};

/// All tracks of a run, per camera in SequenceInfo::cameras order, each list sorted by id.
struct MaskTrackTable {
    std::vector<std::vector<MaskTrack>> cameras;

    /// The track with this id in camera c, or nullptr.
    [[nodiscard]] const MaskTrack* find(std::size_t camera, std::uint16_t id) const {
        if (camera >= cameras.size()) return nullptr;
        const std::vector<MaskTrack>& list = cameras[camera];
        std::size_t lo = 0;
        std::size_t hi = list.size();
        while (lo < hi) {
            const std::size_t mid = (lo + hi) / 2;
            if (list[mid].id < id) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        return lo < list.size() && list[lo].id == id ? &list[lo] : nullptr;
    }
};

}  // namespace zopp::core
