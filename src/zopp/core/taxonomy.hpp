// SPDX-License-Identifier: MIT
// The class taxonomy of docs/conventions.md: Waymo's 3D segmentation classes, then barrier
// (nuScenes' tenth detection class). The numeric value of each enumerator is its class id on
// disk (0 = unlabeled, car = 1, ..., sidewalk = 22, barrier = 23); new classes are appended so
// that the ids of files already written never change.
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
    // Appended things (after the stuff, so earlier ids keep their values).
    kBarrier,  ///< nuScenes barrier: temporary road barriers, jersey barriers
};

/// Number of class ids, unlabeled included (ids are 0 .. kNumClasses - 1).
inline constexpr std::size_t kNumClasses = 24;

/// Every class but unlabeled, in id order.
[[nodiscard]] const std::array<ClassId, kNumClasses - 1>& labeled_classes();

/// The class's name as written in files and prompts ("car", "traffic_light", "unlabeled").
[[nodiscard]] std::string_view class_name(ClassId id);

/// The class with that name, if any.
[[nodiscard]] std::optional<ClassId> class_from_name(std::string_view name);

/// The class with that on-disk id, if the id is in range.
[[nodiscard]] std::optional<ClassId> class_from_id(unsigned id);

/// Things are countable objects with instances and boxes (car .. motorcycle, and barrier); the
/// rest is stuff.
[[nodiscard]] constexpr bool is_thing(ClassId id) {
    return (id >= ClassId::kCar && id <= ClassId::kMotorcycle) || id == ClassId::kBarrier;
}

/// The detection group of a thing class (docs/conventions.md): "vehicle" for car, truck, bus and
/// other_vehicle; "cyclist" for bicyclist and bicycle; otherwise the class's own name
/// ("pedestrian", "sign", "motorcyclist", "barrier", ...). Stuff classes have no group (empty view).
[[nodiscard]] std::string_view detection_group(ClassId id);

}  // namespace zopp::core
