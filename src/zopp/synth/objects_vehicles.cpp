// SPDX-License-Identifier: MIT
// The synthetic object models (objects.hpp). Vehicles: car, truck, bus, other_vehicle.
#include <algorithm>
#include <array>
#include <numbers>

#include "zopp/synth/object_parts.hpp"
#include "zopp/synth/objects.hpp"

namespace zopp::synth {

using namespace detail;  // the parts and materials

ObjectModel make_car(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kCar;
    const double l = rng.uniform(4.1, 4.9);
    const double w = rng.uniform(1.75, 1.95);
    const double h = rng.uniform(1.4, 1.62);
    m.size = {l, w, h};
    const Material body = paint(rng);
    const double r = 0.32;
    const double belt = rng.uniform(0.9, 1.0);  // top of the body, bottom of the cabin
    m.parts.push_back(box(m.class_id, body, {0.0, 0.0, 0.5 * (0.25 + belt)},
                          {0.5 * l, 0.5 * w - 0.02, 0.5 * (belt - 0.25)}));
    // The cabin: shorter, narrower and set back; glass all round, a painted roof.
    const double cabin_l = rng.uniform(0.45, 0.56) * l;
    const double cabin_x = -rng.uniform(0.02, 0.1) * l;
    m.parts.push_back(box(m.class_id, glass(), {cabin_x, 0.0, 0.5 * (belt + h - 0.06)},
                          {0.5 * cabin_l, 0.5 * w - 0.1, 0.5 * (h - 0.06 - belt)}));
    m.parts.push_back(box(m.class_id, body, {cabin_x, 0.0, h - 0.03},
                          {0.5 * cabin_l - 0.08, 0.5 * w - 0.14, 0.03}));
    add_wheels(m, r, 0.5 * l - 0.85, -0.5 * l + 0.8, w);
    add_lamps(m, l, w, 0.5 * (0.25 + belt) + 0.1);
    return m;
}

ObjectModel make_truck(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kTruck;
    const double l = rng.uniform(6.5, 10.0);
    const double w = rng.uniform(2.3, 2.5);
    const double h = rng.uniform(3.0, 3.8);
    m.size = {l, w, h};
    const Material cab = paint(rng);
    const Material cargo = mat(0.8F, 0.8F, 0.78F, 0.5F);
    const double cab_l = 2.2;
    const double cab_h = std::min(h, 2.8);
    // Cab at the front, cargo box behind with a gap, a chassis underneath.
    m.parts.push_back(box(m.class_id, cab, {0.5 * l - 0.5 * cab_l, 0.0, 0.5 * (0.5 + cab_h - 0.7)},
                          {0.5 * cab_l, 0.5 * w - 0.05, 0.5 * (cab_h - 0.7 - 0.5)}));
    m.parts.push_back(box(m.class_id, glass(), {0.5 * l - 0.5 * cab_l, 0.0, cab_h - 0.35},
                          {0.5 * cab_l - 0.05, 0.5 * w - 0.08, 0.35}));
    const double cargo_l = l - cab_l - 0.3;
    m.parts.push_back(box(m.class_id, cargo, {-0.5 * l + 0.5 * cargo_l, 0.0, 0.5 * (0.9 + h)},
                          {0.5 * cargo_l, 0.5 * w, 0.5 * (h - 0.9)}));
    m.parts.push_back(box(m.class_id, mat(0.1F, 0.1F, 0.1F, 0.1F), {0.0, 0.0, 0.65},
                          {0.5 * l - 0.3, 0.5 * w - 0.35, 0.2}));
    add_wheels(m, 0.5, 0.5 * l - 1.2, -0.5 * l + 1.3, w);
    add_lamps(m, l, w, 0.8);
    return m;
}

ObjectModel make_bus(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kBus;
    const double l = rng.uniform(10.0, 12.5);
    const double w = 2.5;
    const double h = rng.uniform(3.0, 3.3);
    m.size = {l, w, h};
    const Material body = paint(rng);
    const double roof = h - 0.3;
    m.parts.push_back(box(m.class_id, body, {0.0, 0.0, 0.5 * (0.35 + roof)},
                          {0.5 * l, 0.5 * w - 0.03, 0.5 * (roof - 0.35)}));
    // A window band flush with the sides and an air-conditioning unit on the roof.
    m.parts.push_back(box(m.class_id, glass(), {0.1, 0.0, 1.85}, {0.5 * l - 0.4, 0.5 * w, 0.55}));
    m.parts.push_back(box(m.class_id, mat(0.7F, 0.7F, 0.7F, 0.4F), {-0.15 * l, 0.0, roof + 0.15},
                          {1.5, 0.8, 0.15}));
    add_wheels(m, 0.5, 0.5 * l - 2.4, -0.5 * l + 2.8, w);
    add_lamps(m, l, w, 0.8);
    return m;
}

ObjectModel make_other_vehicle(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kOtherVehicle;
    const double l = rng.uniform(5.0, 7.5);
    const double w = rng.uniform(2.2, 2.4);
    const double h = rng.uniform(2.6, 3.2);
    m.size = {l, w, h};
    // A tanker: a cab and an elongated tank (an ellipsoid), a flat chassis.
    const Material cab = paint(rng);
    const double cab_l = 2.0;
    m.parts.push_back(box(m.class_id, cab, {0.5 * l - 0.5 * cab_l, 0.0, 0.5 * (0.5 + 2.4)},
                          {0.5 * cab_l, 0.5 * w - 0.05, 0.5 * (2.4 - 0.5)}));
    m.parts.push_back(box(m.class_id, mat(0.12F, 0.12F, 0.12F, 0.1F), {0.0, 0.0, 0.7},
                          {0.5 * l - 0.2, 0.5 * w - 0.3, 0.2}));
    const double tank_l = l - cab_l - 0.2;
    const double rz = 0.5 * (h - 0.9);
    m.parts.push_back(ellipsoid(m.class_id, mat(0.75F, 0.76F, 0.78F, 0.6F),
                                {-0.5 * l + 0.5 * tank_l, 0.0, 0.9 + rz},
                                {0.5 * tank_l, 0.5 * w - 0.05, rz}));
    add_wheels(m, 0.48, 0.5 * l - 1.0, -0.5 * l + 1.2, w);
    add_lamps(m, l, w, 0.8);
    return m;
}

}  // namespace zopp::synth
