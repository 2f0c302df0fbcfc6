// SPDX-License-Identifier: MIT
// Steps 1 and 2 of the oracle: what each frame shows, then the tracker over time.
#include <algorithm>
#include <map>

#include "zopp/vision/oracle_impl.hpp"
#include "zopp/vision/random.hpp"

namespace zopp::vision {
namespace oracle_detail {

std::vector<ObjectStats> frame_stats(const core::Image16& mask) {
    std::vector<ObjectStats> stats;
    std::size_t last = 0;
    for (int y = 0; y < mask.height_px; ++y) {
        for (int x = 0; x < mask.width_px; ++x) {
            const std::uint32_t id =
                mask.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(mask.width_px) +
                            static_cast<std::size_t>(x)];
            if (id == 0) continue;
            if (last >= stats.size() || stats[last].id != id) {
                last = static_cast<std::size_t>(
                    std::find_if(stats.begin(), stats.end(),
                                 [&](const ObjectStats& s) { return s.id == id; }) -
                    stats.begin());
                if (last == stats.size()) stats.push_back({id, y, y, 0});
            }
            ObjectStats& s = stats[last];
            s.max_y = y;  // rows are scanned in order
            ++s.area;
        }
    }
    std::sort(stats.begin(), stats.end(),
              [](const ObjectStats& a, const ObjectStats& b) { return a.id < b.id; });
    return stats;
}

}  // namespace oracle_detail

using namespace oracle_detail;

std::uint16_t CameraOracle::Impl::new_track(std::uint32_t object, ClassId object_class, double s) {
    if (tracks.size() > 65535) return 0;  // the id space of a uint16 mask is full
    const auto id = static_cast<std::uint16_t>(tracks.size());
    TrackInfo info{object, object_class, object_class, 0.5 + 0.5 * s};
    const int group = similar_class_group(object_class);
    if (group != 0 &&
        uniform01(hash_key({seed, cam, kConfuse, id})) < config.noise.class_confusion) {
        const std::vector<ClassId>& members = similar_groups()[static_cast<std::size_t>(group)];
        std::vector<ClassId> others;
        for (const ClassId c : members)
            if (c != object_class && prompt_of[static_cast<std::size_t>(c)] >= 0)
                others.push_back(c);
        if (!others.empty()) {
            const std::uint64_t pick = hash_key({seed, cam, kConfuseWhich, id}) % others.size();
            info.class_id = others[static_cast<std::size_t>(pick)];
        }
    }
    tracks.push_back(info);
    return id;
}

// 2. The tracker, frame by frame in time order: detection at keyframes, propagation, loss, id
// switches. Sequential (it is a recursion over time) and cheap: objects, not pixels.
void CameraOracle::Impl::track() {
    const NoiseProfile& noise = config.noise;
    const std::size_t n = stats.size();
    assignment.assign(n, {});
    const double height_span = std::max(1e-12, noise.full_height - noise.min_height);
    auto found_fraction = [&](int h) {
        return smoothstep((static_cast<double>(h) / height - noise.min_height) / height_span);
    };
    const double min_area_px = noise.min_area * width * height;
    struct ObjectState {
        std::uint16_t track = 0;
        std::size_t last_frame = 0;
    };
    std::map<std::uint32_t, ObjectState> state;
    const std::size_t gap = static_cast<std::size_t>(std::max(1, noise.sam_gap_frames));
    for (std::size_t f = 0; f < n; ++f) {
        const bool keyframe = f % gap == 0;
        for (const ObjectStats& s : stats[f]) {
            const ClassId object_class = class_of(s.id);
            if (!core::is_thing(object_class) ||
                prompt_of[static_cast<std::size_t>(object_class)] < 0)
                continue;
            ObjectState& st = state[s.id];
            const double found = found_fraction(s.height());
            const bool big_enough = s.area >= min_area_px;
            if (st.track != 0) {
                // DeAOT keeps an object through a short disappearance (its memory), not longer.
                const bool continuous =
                    f - st.last_frame <= static_cast<std::size_t>(std::max(1, noise.memory_frames));
                const double p_lose = noise.lose_base + noise.lose_small * (1.0 - found);
                if (!continuous || !big_enough ||
                    uniform01(hash_key({seed, cam, f, s.id, kLose})) < p_lose) {
                    st.track = 0;
                } else if (uniform01(hash_key({seed, cam, f, s.id, kSwitch})) < noise.id_switch) {
                    st.track = new_track(s.id, object_class, found);
                    if (st.track != 0) ++id_switches;
                }
            }
            if (st.track == 0 && keyframe && big_enough &&
                uniform01(hash_key({seed, cam, f, s.id, kDetect})) < noise.detect_max * found) {
                st.track = new_track(s.id, object_class, found);
            }
            if (st.track != 0) {
                st.last_frame = f;
                assignment[f].emplace_back(s.id, st.track);
            }
        }
    }
}

}  // namespace zopp::vision
