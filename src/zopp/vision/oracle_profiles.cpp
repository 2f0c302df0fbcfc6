// SPDX-License-Identifier: MIT
// The oracle's noise profiles, default prompts and similar-class groups.
#include <algorithm>
#include <array>
#include <string>

#include "zopp/vision/oracle_impl.hpp"

namespace zopp::vision {
namespace oracle_detail {

const std::array<std::vector<ClassId>, 4>& similar_groups() {
    static const std::array<std::vector<ClassId>, 4> groups{
        std::vector<ClassId>{},
        {ClassId::kTruck, ClassId::kBus, ClassId::kOtherVehicle},
        {ClassId::kBicycle, ClassId::kMotorcycle},
        {ClassId::kBicyclist, ClassId::kMotorcyclist}};
    return groups;
}

}  // namespace oracle_detail

using core::ClassId;

int similar_class_group(ClassId id) {
    const auto& groups = oracle_detail::similar_groups();
    for (std::size_t g = 1; g < groups.size(); ++g) {
        if (std::find(groups[g].begin(), groups[g].end(), id) != groups[g].end())
            return static_cast<int>(g);
    }
    return 0;
}

std::span<const std::string_view> builtin_profile_names() {
    static constexpr std::array<std::string_view, 3> kNames{"ideal", "samtrack", "harsh"};
    return kNames;
}

std::optional<NoiseProfile> builtin_profile(std::string_view name) {
    if (name == "samtrack") return NoiseProfile{};
    if (name == "ideal") {
        NoiseProfile p;
        p.min_height = 0.0;
        p.full_height = 1e-9;
        p.detect_max = 1.0;
        p.min_area = 0.0;
        p.memory_frames = 1 << 30;
        p.sam_gap_frames = 1;
        p.lose_small = 0.0;
        p.lose_base = 0.0;
        p.id_switch = 0.0;
        p.boundary_flip = 0.0;
        p.dilate = 0.0;
        p.erode = 0.0;
        p.class_confusion = 0.0;
        p.class_share = 0.0;
        p.track_noise = 0.0;
        return p;
    }
    if (name == "harsh") {
        NoiseProfile p;
        p.min_height = 0.03;
        p.full_height = 0.25;
        p.detect_max = 0.9;
        p.min_area = 3e-4;
        p.sam_gap_frames = 10;
        p.lose_small = 0.15;
        p.lose_base = 0.01;
        p.id_switch = 0.02;
        p.boundary_flip = 0.4;
        p.dilate = 0.4;
        p.erode = 0.4;
        p.class_confusion = 0.2;
        p.class_share = 0.85;
        p.track_noise = 0.7;
        return p;
    }
    return std::nullopt;
}

std::vector<Prompt> default_prompts() {
    std::vector<Prompt> prompts;
    for (const ClassId id : core::labeled_classes()) {
        std::string text(core::class_name(id));
        std::replace(text.begin(), text.end(), '_', ' ');
        prompts.push_back({std::move(text), id});
    }
    return prompts;
}

}  // namespace zopp::vision
