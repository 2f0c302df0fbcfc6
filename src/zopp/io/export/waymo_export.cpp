// SPDX-License-Identifier: MIT
// Waymo Open Dataset: one serialized waymo.open_dataset.Objects (waymo_objects.proto) holding
// every box of the run, in the vehicle frame of its frame, as the metrics tools and the
// submission builder read it (context_name = the sequence's name, frame_timestamp_micros = the
// frame's timestamp).
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/waymo_objects.pb.h"
#include "zopp/io/export/writers.hpp"

namespace zopp::io::exports {
namespace {

using core::ClassId;
namespace wod = waymo::open_dataset;

std::optional<wod::Label::Type> waymo_type(ClassId id) {
    switch (id) {
        case ClassId::kCar:
        case ClassId::kTruck:
        case ClassId::kBus:
        case ClassId::kOtherVehicle:
        case ClassId::kMotorcycle:
        case ClassId::kMotorcyclist:  // Waymo labels motorcycles (ridden or not) as vehicles
            return wod::Label::TYPE_VEHICLE;
        case ClassId::kPedestrian:
            return wod::Label::TYPE_PEDESTRIAN;
        case ClassId::kSign:
            return wod::Label::TYPE_SIGN;
        case ClassId::kBicyclist:
        case ClassId::kBicycle:
            return wod::Label::TYPE_CYCLIST;
        default:
            return std::nullopt;  // traffic lights, poles, cones, barriers: no Waymo type
    }
}

}  // namespace

void write_waymo(const ExportRun& run,
                 const ExportOptions&,
                 const Out& out,
                 const ExportProgress& progress) {
    wod::Objects objects;
    for (std::size_t f = 0; f < run.info.frame_count; ++f) {
        const auto micros = static_cast<std::int64_t>(std::llround(run.poses[f].timestamp_s * 1e6));
        for (const ExportBox& b : run.frames[f]) {
            const std::optional<wod::Label::Type> type = waymo_type(b.class_id);
            if (!type) continue;
            wod::Object* object = objects.add_objects();
            object->set_context_name(run.info.name);
            object->set_frame_timestamp_micros(micros);
            object->set_score(static_cast<float>(b.score));
            wod::Label* label = object->mutable_object();
            label->set_type(*type);
            label->set_id(std::to_string(b.track_id));
            label->set_num_lidar_points_in_box(static_cast<std::int32_t>(b.num_points));
            wod::Label::Box* box = label->mutable_box();
            box->set_center_x(b.box.center.x());
            box->set_center_y(b.box.center.y());
            box->set_center_z(b.box.center.z());
            box->set_length(b.box.size.x());
            box->set_width(b.box.size.y());
            box->set_height(b.box.size.z());
            // Waymo's range is [-pi, pi), zopp's (-pi, pi].
            box->set_heading(b.box.heading_rad >= std::numbers::pi ? -std::numbers::pi
                                                                   : b.box.heading_rad);
            const Eigen::Vector3d v = velocity_in_vehicle(b, run.poses[f]);
            label->mutable_metadata()->set_speed_x(v.x());
            label->mutable_metadata()->set_speed_y(v.y());
        }
    }
    std::string bytes;
    if (!objects.SerializeToString(&bytes)) {
        throw std::runtime_error((out / "objects.bin").string() + ": cannot serialize");
    }
    write_export_text(out / "objects.bin", bytes);
    if (progress) progress(1.0);
}

}  // namespace zopp::io::exports
