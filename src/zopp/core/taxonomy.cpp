// SPDX-License-Identifier: MIT
#include "zopp/core/taxonomy.hpp"

namespace zopp::core {
namespace {

constexpr std::array<std::string_view, kNumClasses> kNames{
    "unlabeled",     "car",           "truck",     "bus",
    "other_vehicle", "motorcyclist",  "bicyclist", "pedestrian",
    "sign",          "traffic_light", "pole",      "construction_cone",
    "bicycle",       "motorcycle",    "building",  "vegetation",
    "tree_trunk",    "curb",          "road",      "lane_marker",
    "other_ground",  "walkable",      "sidewalk",  "barrier",
};

constexpr std::array<ClassId, kNumClasses - 1> make_labeled() {
    std::array<ClassId, kNumClasses - 1> classes{};
    for (std::size_t i = 0; i < classes.size(); ++i)
        classes[i] = static_cast<ClassId>(i + 1);
    return classes;
}

constexpr std::array<ClassId, kNumClasses - 1> kLabeled = make_labeled();

}  // namespace

const std::array<ClassId, kNumClasses - 1>& labeled_classes() {
    return kLabeled;
}

std::string_view class_name(ClassId id) {
    return kNames[static_cast<std::size_t>(id)];
}

std::optional<ClassId> class_from_name(std::string_view name) {
    for (std::size_t i = 0; i < kNames.size(); ++i) {
        if (kNames[i] == name) return static_cast<ClassId>(i);
    }
    return std::nullopt;
}

std::optional<ClassId> class_from_id(unsigned id) {
    if (id >= kNumClasses) return std::nullopt;
    return static_cast<ClassId>(id);
}

std::string_view detection_group(ClassId id) {
    switch (id) {
        case ClassId::kCar:
        case ClassId::kTruck:
        case ClassId::kBus:
        case ClassId::kOtherVehicle:
            return "vehicle";
        case ClassId::kBicyclist:
        case ClassId::kBicycle:
            return "cyclist";
        default:
            return is_thing(id) ? class_name(id) : std::string_view{};
    }
}

}  // namespace zopp::core
