// SPDX-License-Identifier: MIT
// The class taxonomy of docs/conventions.md: Waymo's 3D segmentation classes. The numeric value
// of each enumerator is its class id on disk (0 = unlabeled, car = 1, ..., sidewalk = 22).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace zopp::core {

enum class ClassId : std::uint8_t {
    kUnlabeled = 0,
    // Things.
    kCar,
    kTruck,
    kBus,
    kOtherVehicle,
    kMotorcyclist,
    kBicyclist,
    kPedestrian,
    kSign,
    kTrafficLight,
    kPole,
    kConstructionCone,
    kBicycle,
    kMotorcycle,
    // Stuff.
    kBuilding,
    kVegetation,
    kTreeTrunk,
    kCurb,
    kRoad,
    kLaneMarker,
    kOtherGround,
    kWalkable,
    kSidewalk,
};

/// Number of class ids, unlabeled included (ids are 0 .. kNumClasses - 1).
inline constexpr std::size_t kNumClasses = 23;

/// Every class but unlabeled, in id order.
[[nodiscard]] const std::array<ClassId, kNumClasses - 1>& labeled_classes();

/// The class's name as written in files and prompts ("car", "traffic_light", "unlabeled").
[[nodiscard]] std::string_view class_name(ClassId id);

/// The class with that name, if any.
[[nodiscard]] std::optional<ClassId> class_from_name(std::string_view name);

/// The class with that on-disk id, if the id is in range.
[[nodiscard]] std::optional<ClassId> class_from_id(unsigned id);

/// Things are countable objects with instances and boxes; the rest is stuff.
[[nodiscard]] constexpr bool is_thing(ClassId id) {
    return id >= ClassId::kCar && id <= ClassId::kMotorcycle;
}

/// The detection group of a thing class (docs/conventions.md): "vehicle" for car, truck, bus and
/// other_vehicle; "cyclist" for bicyclist and bicycle; otherwise the class's own name
/// ("pedestrian", "sign", "motorcyclist", ...). Stuff classes have no group (empty view).
[[nodiscard]] std::string_view detection_group(ClassId id);

}  // namespace zopp::core
