// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "zopp/core/angle.hpp"
#include "zopp/io/waymo/waymo_convert.hpp"

namespace zopp::io::waymo {
namespace detail {
namespace {

constexpr double kDynamicSpeedMps = 0.5;  // a track moving faster than this at any frame is dynamic

}  // namespace

void add_laser_labels(const RecordContext& where,
                      const wire::Frame& frame,
                      std::size_t frame_index,
                      TrackBuilder& builder) {
    for (int i = 0; i < frame.laser_labels_size(); ++i) {
        const wire::Label& label = frame.laser_labels(i);
        const std::string field = "laser_labels[" + std::to_string(i) + "]";
        const std::optional<core::ClassId> class_id = class_of_label_type(label.type());
        if (!class_id) continue;  // TYPE_UNKNOWN: zopp has no class for it
        const wire::Box& b = label.box();
        core::TrackBox box;
        box.frame = frame_index;
        box.box.center = {b.center_x(), b.center_y(), b.center_z()};
        box.box.size = {b.length(), b.width(), b.height()};
        // Waymo normalises headings to [-pi, pi), zopp to (-pi, pi].
        box.box.heading_rad = core::wrap_angle_rad(b.heading());
        if (!(box.box.size.minCoeff() > 0.0) || !box.box.center.allFinite() ||
            !std::isfinite(box.box.heading_rad)) {
            where.fail(field + ".box: size must be positive and every value finite");
        }
        box.num_points = static_cast<std::uint32_t>(std::max(0, label.num_lidar_points_in_box()));
        // UNKNOWN (unset) counts as LEVEL_1, as in Waymo's metrics.
        box.difficulty = label.detection_difficulty_level() == 2 ? 2 : 1;
        auto [it, inserted] = builder.index_of_id.emplace(label.id(), builder.tracks.size());
        if (inserted) {
            core::Track track;
            track.id = static_cast<std::uint32_t>(builder.tracks.size() + 1);
            track.class_id = *class_id;
            builder.tracks.push_back(track);
            builder.max_speed_mps.push_back(0.0);
        }
        core::Track& track = builder.tracks[it->second];
        if (!track.boxes.empty() && track.boxes.back().frame == frame_index) {
            where.fail(field + ": object id \"" + label.id() + "\" labelled twice in one frame");
        }
        track.boxes.push_back(box);
        builder.max_speed_mps[it->second] =
            std::max(builder.max_speed_mps[it->second],
                     std::hypot(label.metadata().speed_x(), label.metadata().speed_y()));
    }
}

void set_motion_states(TrackBuilder& builder) {
    for (std::size_t i = 0; i < builder.tracks.size(); ++i) {
        builder.tracks[i].motion = builder.max_speed_mps[i] > kDynamicSpeedMps
                                       ? core::MotionState::kDynamic
                                       : core::MotionState::kStatic;
    }
}

}  // namespace detail

std::optional<core::ClassId> class_of_label_type(int type) {
    switch (type) {
        case 1:
            return core::ClassId::kCar;  // TYPE_VEHICLE: every vehicle; zopp's "vehicle" group
        case 2:
            return core::ClassId::kPedestrian;
        case 3:
            return core::ClassId::kSign;
        case 4:
            return core::ClassId::kBicyclist;  // TYPE_CYCLIST: rider and bicycle
        default:
            return std::nullopt;
    }
}

core::ClassId class_of_camera_segmentation(int type) {
    using core::ClassId;
    // camera_segmentation.proto CameraSegmentation.Type, 0..28.
    static const std::array<ClassId, 29> table = {
        ClassId::kUnlabeled,         // 0 UNDEFINED
        ClassId::kUnlabeled,         // 1 EGO_VEHICLE
        ClassId::kCar,               // 2 CAR
        ClassId::kTruck,             // 3 TRUCK
        ClassId::kBus,               // 4 BUS
        ClassId::kOtherVehicle,      // 5 OTHER_LARGE_VEHICLE
        ClassId::kBicycle,           // 6 BICYCLE (no rider)
        ClassId::kMotorcycle,        // 7 MOTORCYCLE (no rider)
        ClassId::kOtherVehicle,      // 8 TRAILER
        ClassId::kPedestrian,        // 9 PEDESTRIAN
        ClassId::kBicyclist,         // 10 CYCLIST
        ClassId::kMotorcyclist,      // 11 MOTORCYCLIST
        ClassId::kUnlabeled,         // 12 BIRD
        ClassId::kUnlabeled,         // 13 GROUND_ANIMAL
        ClassId::kConstructionCone,  // 14 CONSTRUCTION_CONE_POLE
        ClassId::kPole,              // 15 POLE
        ClassId::kUnlabeled,         // 16 PEDESTRIAN_OBJECT
        ClassId::kSign,              // 17 SIGN
        ClassId::kTrafficLight,      // 18 TRAFFIC_LIGHT
        ClassId::kBuilding,          // 19 BUILDING
        ClassId::kRoad,              // 20 ROAD
        ClassId::kLaneMarker,        // 21 LANE_MARKER
        ClassId::kRoad,              // 22 ROAD_MARKER (3D segmentation counts them as road)
        ClassId::kSidewalk,          // 23 SIDEWALK (curbs included)
        ClassId::kVegetation,        // 24 VEGETATION (trunks included)
        ClassId::kUnlabeled,         // 25 SKY
        ClassId::kOtherGround,       // 26 GROUND
        ClassId::kUnlabeled,         // 27 DYNAMIC
        ClassId::kUnlabeled,         // 28 STATIC
    };
    if (type < 0 || type >= static_cast<int>(table.size())) return ClassId::kUnlabeled;
    return table[static_cast<std::size_t>(type)];
}

}  // namespace zopp::io::waymo
