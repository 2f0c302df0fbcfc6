// SPDX-License-Identifier: MIT
#include "zopp/io/nuscenes/nuscenes_convert.hpp"

#include <array>

#include "zopp/io/error.hpp"
#include "zopp/io/nuscenes/nuscenes_common.hpp"

namespace zopp::io::nuscenes {

std::optional<core::ClassId> class_of_detection_name(std::string_view name) {
    using core::ClassId;
    if (name == "car") return ClassId::kCar;
    if (name == "truck") return ClassId::kTruck;
    if (name == "trailer") return ClassId::kOtherVehicle;
    if (name == "bus") return ClassId::kBus;
    if (name == "construction_vehicle") return ClassId::kOtherVehicle;
    if (name == "bicycle") return ClassId::kBicycle;
    if (name == "motorcycle") return ClassId::kMotorcycle;
    if (name == "pedestrian") return ClassId::kPedestrian;
    if (name == "traffic_cone") return ClassId::kConstructionCone;
    if (name == "barrier") return ClassId::kBarrier;
    return std::nullopt;
}

core::ClassId class_of_lidarseg16(unsigned id) {
    using core::ClassId;
    static const std::array<ClassId, 17> table = {
        ClassId::kUnlabeled,         // 0 noise / ignore
        ClassId::kBarrier,           // 1 barrier
        ClassId::kBicycle,           // 2 bicycle
        ClassId::kBus,               // 3 bus
        ClassId::kCar,               // 4 car
        ClassId::kOtherVehicle,      // 5 construction_vehicle
        ClassId::kMotorcycle,        // 6 motorcycle
        ClassId::kPedestrian,        // 7 pedestrian
        ClassId::kConstructionCone,  // 8 traffic_cone
        ClassId::kOtherVehicle,      // 9 trailer
        ClassId::kTruck,             // 10 truck
        ClassId::kRoad,              // 11 driveable_surface
        ClassId::kOtherGround,       // 12 other_flat
        ClassId::kSidewalk,          // 13 sidewalk
        ClassId::kWalkable,          // 14 terrain (grass, soil: Waymo's "walkable")
        ClassId::kBuilding,          // 15 manmade
        ClassId::kVegetation,        // 16 vegetation
    };
    return id < table.size() ? table[id] : ClassId::kUnlabeled;
}

void convert_nuscenes(const std::filesystem::path& input,
                      const std::filesystem::path& out,
                      const ConvertProgress& progress) {
    if (std::filesystem::is_regular_file(input / "derived" / "info.json")) {
        detail::convert_mmdet3d(input, out, progress);
    } else if (std::filesystem::is_regular_file(input / "derived" / "frames.json")) {
        detail::convert_keyframes(input, out, progress);
    } else {
        throw InputError(input,
                         "not a nuScenes sample folder: expected derived/info.json "
                         "(mmdetection3d info) or derived/frames.json (keyframes)");
    }
}

}  // namespace zopp::io::nuscenes
