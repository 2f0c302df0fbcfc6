// SPDX-License-Identifier: MIT
// The synthetic object models (objects.hpp). People and two-wheelers: pedestrian, cyclist,
// motorcyclist, parked bicycle.
#include <algorithm>
#include <array>
#include <numbers>

#include "zopp/synth/object_parts.hpp"
#include "zopp/synth/objects.hpp"

namespace zopp::synth {

using namespace detail;  // the parts and materials

ObjectModel make_pedestrian(Rng& rng, bool walking) {
    ObjectModel m;
    m.class_id = ClassId::kPedestrian;
    const double h = rng.uniform(1.55, 1.9);
    const double shoulders = rng.uniform(0.2, 0.24);
    const double swing = walking ? rng.uniform(0.16, 0.22) : 0.0;
    m.size = {walking ? 0.9 : 0.55, 2.0 * shoulders + 0.16, h};
    const Material shirt = clothes(rng);
    const Material trousers = clothes(rng);
    const double hip = 0.48 * h;
    const double shoulder = 0.81 * h;
    for (const double side : {-1.0, 1.0}) {
        Part leg =
            frustum(ClassId::kPedestrian, trousers, 0.0, side * 0.1, 0.0, 0.065, 0.09, hip + 0.05);
        leg.swing_m = swing;
        leg.swing_phase_rad = side > 0.0 ? 0.0 : std::numbers::pi;
        m.parts.push_back(leg);
        Part arm = frustum(ClassId::kPedestrian, shirt, 0.0, side * (shoulders + 0.03),
                           shoulder - 0.36 * h, 0.04, 0.05, 0.34 * h);
        arm.swing_m = 0.6 * swing;
        arm.swing_phase_rad = side > 0.0 ? std::numbers::pi : 0.0;
        m.parts.push_back(arm);
    }
    m.parts.push_back(ellipsoid(ClassId::kPedestrian, shirt, {0.0, 0.0, 0.5 * (hip + shoulder)},
                                {0.13, shoulders, 0.5 * (shoulder - hip) + 0.04}));
    const double head_r = 0.5 * (h - shoulder) - 0.01;
    m.parts.push_back(ellipsoid(ClassId::kPedestrian, skin(rng), {0.01, 0.0, h - head_r - 0.005},
                                {0.95 * head_r, 0.85 * head_r, head_r}));
    return m;
}

ObjectModel make_cyclist(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kBicyclist;
    m.size = {1.8, 0.64, 1.85};
    add_bicycle(m, rng, ClassId::kBicycle);
    add_rider(m, rng, ClassId::kBicyclist, -0.25, 0.98, rng.chance(0.6));
    return m;
}

ObjectModel make_motorcyclist(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kMotorcyclist;
    m.size = {2.15, 0.85, 1.78};
    const Material body = paint(rng);
    const ClassId moto = ClassId::kMotorcycle;
    for (const double x : {-0.72, 0.72}) {
        m.parts.push_back(ellipsoid(moto, tyre(), {x, 0.0, 0.32}, {0.32, 0.07, 0.32}));
    }
    m.parts.push_back(box(moto, body, {0.0, 0.0, 0.6}, {0.55, 0.18, 0.2}));
    m.parts.push_back(ellipsoid(moto, body, {0.3, 0.0, 0.85}, {0.3, 0.2, 0.14}));  // tank
    m.parts.push_back(
        box(moto, mat(0.05F, 0.05F, 0.05F, 0.1F), {-0.35, 0.0, 0.82}, {0.35, 0.15, 0.06}));  // seat
    m.parts.push_back(box(moto, body, {0.68, 0.0, 0.95}, {0.04, 0.36, 0.03}));  // handlebar
    m.parts.push_back(box(moto, lamp(0.95F, 0.95F, 0.85F), {1.05, 0.0, 0.9}, {0.02, 0.1, 0.08}));
    add_rider(m, rng, ClassId::kMotorcyclist, -0.3, 0.88, true);
    return m;
}

ObjectModel make_parked_bicycle(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kBicycle;
    m.size = {1.8, 0.6, 1.1};
    add_bicycle(m, rng, ClassId::kBicycle);
    return m;
}

}  // namespace zopp::synth
