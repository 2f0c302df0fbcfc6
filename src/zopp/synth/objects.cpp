// SPDX-License-Identifier: MIT
#include "zopp/synth/objects.hpp"

#include <algorithm>
#include <array>
#include <numbers>

namespace zopp::synth {
namespace {

using core::ClassId;

Material mat(float r, float g, float b, float reflectance, Pattern pattern = Pattern::kPlain) {
    return Material{{r, g, b}, reflectance, pattern};
}

Part box(ClassId c, const Material& m, Eigen::Vector3d center, Eigen::Vector3d half) {
    Part p;
    p.shape = Shape::kBox;
    p.center = center;
    p.half = half;
    p.class_id = c;
    p.material = m;
    return p;
}

Part ellipsoid(ClassId c, const Material& m, Eigen::Vector3d center, Eigen::Vector3d radii) {
    Part p = box(c, m, center, radii);
    p.shape = Shape::kEllipsoid;
    return p;
}

Part frustum(ClassId c,
             const Material& m,
             double x,
             double y,
             double z0,
             double r_bottom,
             double r_top,
             double height) {
    Part p = box(c, m, {x, y, z0}, {r_bottom, r_top, height});
    p.shape = Shape::kFrustum;
    return p;
}

// Vehicle paints: a few common colours, some dark, some bright.
Material paint(Rng& rng) {
    static constexpr std::array<std::array<float, 3>, 9> kColors{{{0.85F, 0.85F, 0.85F},
                                                                  {0.08F, 0.08F, 0.09F},
                                                                  {0.45F, 0.46F, 0.48F},
                                                                  {0.62F, 0.08F, 0.07F},
                                                                  {0.1F, 0.18F, 0.45F},
                                                                  {0.75F, 0.73F, 0.68F},
                                                                  {0.2F, 0.32F, 0.22F},
                                                                  {0.9F, 0.75F, 0.2F},
                                                                  {0.3F, 0.3F, 0.32F}}};
    const auto& c = kColors[rng.below(kColors.size())];
    const float luminance = (c[0] + c[1] + c[2]) / 3.0F;
    return mat(c[0], c[1], c[2], 0.15F + 0.4F * luminance);
}

Material glass() {
    return mat(0.06F, 0.08F, 0.1F, 0.05F);
}
Material tyre() {
    return mat(0.04F, 0.04F, 0.04F, 0.06F);
}
Material lamp(float r, float g, float b) {
    return mat(r, g, b, 0.9F, Pattern::kLamp);  // retroreflectors and lenses
}
Material clothes(Rng& rng) {
    const auto r = static_cast<float>(rng.uniform(0.05, 0.8));
    const auto g = static_cast<float>(rng.uniform(0.05, 0.7));
    const auto b = static_cast<float>(rng.uniform(0.05, 0.8));
    return mat(r, g, b, 0.2F + 0.3F * (r + g + b) / 3.0F);
}
Material skin(Rng& rng) {
    const auto t = static_cast<float>(rng.uniform(0.3, 0.9));
    return mat(0.55F * t + 0.2F, 0.4F * t + 0.15F, 0.3F * t + 0.1F, 0.3F);
}

// Four wheels of radius r at the given axle x positions, flush with the box sides.
void add_wheels(ObjectModel& m, double r, double axle_x_front, double axle_x_rear, double width) {
    const double hw = 0.5 * std::min(0.3, 0.12 * width);
    for (const double x : {axle_x_front, axle_x_rear}) {
        for (const double side : {-1.0, 1.0}) {
            m.parts.push_back(
                ellipsoid(m.class_id, tyre(), {x, side * (0.5 * width - hw), r}, {r, hw, r}));
        }
    }
}

// Head and tail lamps on the body's front and rear faces.
void add_lamps(ObjectModel& m, double length, double width, double z) {
    const double hl = 0.5 * length;
    for (const double side : {-1.0, 1.0}) {
        const double y = side * (0.5 * width - 0.25);
        m.parts.push_back(
            box(m.class_id, lamp(0.95F, 0.95F, 0.85F), {hl - 0.02, y, z}, {0.02, 0.15, 0.06}));
        m.parts.push_back(
            box(m.class_id, lamp(0.8F, 0.05F, 0.05F), {-hl + 0.02, y, z}, {0.02, 0.15, 0.06}));
    }
}

// A rider seated at x_seat, seat height z_seat, reaching forward to the handlebar.
void add_rider(ObjectModel& m, Rng& rng, ClassId rider, double x_seat, double z_seat, bool helmet) {
    const Material shirt = clothes(rng);
    const Material trousers = clothes(rng);
    for (const double side : {-1.0, 1.0}) {
        m.parts.push_back(
            frustum(rider, trousers, x_seat + 0.18, side * 0.13, 0.3, 0.06, 0.08, z_seat - 0.3));
    }
    m.parts.push_back(
        ellipsoid(rider, shirt, {x_seat + 0.08, 0.0, z_seat + 0.3}, {0.16, 0.2, 0.3}));
    const Material head = helmet ? paint(rng) : skin(rng);
    m.parts.push_back(
        ellipsoid(rider, head, {x_seat + 0.15, 0.0, z_seat + 0.72}, {0.12, 0.11, 0.13}));
    for (const double side : {-1.0, 1.0}) {  // forearms towards the bar
        m.parts.push_back(
            box(rider, shirt, {x_seat + 0.38, side * 0.2, z_seat + 0.38}, {0.2, 0.045, 0.045}));
    }
}

void add_bicycle(ObjectModel& m, Rng& rng, ClassId bike) {
    const Material frame = paint(rng);
    for (const double x : {-0.52, 0.52}) {
        m.parts.push_back(ellipsoid(bike, tyre(), {x, 0.0, 0.34}, {0.34, 0.025, 0.34}));
    }
    m.parts.push_back(box(bike, frame, {0.0, 0.0, 0.55}, {0.42, 0.025, 0.05}));
    m.parts.push_back(box(bike, frame, {-0.22, 0.0, 0.72}, {0.03, 0.025, 0.22}));  // seat tube
    m.parts.push_back(box(bike, frame, {0.42, 0.0, 0.75}, {0.03, 0.025, 0.28}));   // fork
    m.parts.push_back(box(bike, frame, {0.44, 0.0, 1.04}, {0.03, 0.28, 0.025}));   // handlebar
    m.parts.push_back(box(bike, mat(0.05F, 0.05F, 0.05F, 0.1F), {-0.22, 0.0, 0.95},
                          {0.12, 0.07, 0.03}));  // saddle
}

}  // namespace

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

ObjectModel make_cone(Rng& rng) {
    ObjectModel m;
    m.class_id = ClassId::kConstructionCone;
    const double h = rng.uniform(0.5, 0.75);
    m.size = {0.38, 0.38, h};
    const Material orange = mat(0.95F, 0.35F, 0.05F, 0.7F, Pattern::kStripes);
    m.parts.push_back(box(m.class_id, orange, {0.0, 0.0, 0.015}, {0.19, 0.19, 0.015}));
    m.parts.push_back(frustum(m.class_id, orange, 0.0, 0.0, 0.03, 0.16, 0.025, h - 0.03));
    return m;
}

ObjectModel make_lamp_pole(Rng& rng, double height_m, double arm_m) {
    ObjectModel m;
    m.class_id = ClassId::kPole;
    const double r = rng.uniform(0.09, 0.13);
    m.size = {arm_m + 2.0 * r + 0.3, 2.0 * r + 0.1, height_m};
    const Material metal = mat(0.35F, 0.37F, 0.38F, 0.45F);
    const double x_pole = -0.5 * m.size.x() + r + 0.05;
    m.parts.push_back(frustum(m.class_id, metal, x_pole, 0.0, 0.0, r, 0.75 * r, height_m - 0.25));
    m.parts.push_back(box(m.class_id, metal, {x_pole + 0.5 * arm_m, 0.0, height_m - 0.35},
                          {0.5 * arm_m, 0.05, 0.05}));
    m.parts.push_back(box(m.class_id, lamp(0.95F, 0.92F, 0.75F),
                          {x_pole + arm_m - 0.1, 0.0, height_m - 0.2}, {0.3, 0.14, 0.12}));
    return m;
}

ObjectModel make_post(double height_m, double radius_m) {
    ObjectModel m;
    m.class_id = ClassId::kPole;
    m.size = {2.0 * radius_m, 2.0 * radius_m, height_m};
    m.parts.push_back(frustum(m.class_id, mat(0.55F, 0.56F, 0.57F, 0.55F), 0.0, 0.0, 0.0, radius_m,
                              radius_m, height_m));
    return m;
}

ObjectModel make_sign_plate(Rng& rng, double bottom_m) {
    ObjectModel m;
    m.class_id = ClassId::kSign;
    const double w = rng.uniform(0.5, 0.9);
    const double h = rng.chance(0.5) ? w : rng.uniform(0.3, 0.5);
    m.size = {0.06, w, h};
    m.box_bottom_m = bottom_m;  // the box is tight around the plate, up on its post
    static constexpr std::array<std::array<float, 3>, 4> kFaces{
        {{0.85F, 0.1F, 0.1F}, {0.1F, 0.3F, 0.75F}, {0.95F, 0.85F, 0.1F}, {0.9F, 0.9F, 0.9F}}};
    const auto& c = kFaces[rng.below(kFaces.size())];
    // Sign faces are retroreflective: the brightest LiDAR returns of a street.
    m.parts.push_back(box(m.class_id, mat(c[0], c[1], c[2], 1.0F), {0.0, 0.0, bottom_m + 0.5 * h},
                          {0.03, 0.5 * w, 0.5 * h}));
    return m;
}

ObjectModel make_traffic_light(double bottom_m) {
    ObjectModel m;
    m.class_id = ClassId::kTrafficLight;
    m.size = {0.4, 0.4, 1.05};
    m.box_bottom_m = bottom_m;
    m.parts.push_back(box(m.class_id, mat(0.08F, 0.08F, 0.06F, 0.2F),
                          {-0.02, 0.0, bottom_m + 0.525}, {0.18, 0.18, 0.5}));
    const std::array<std::array<float, 3>, 3> colors{
        {{0.9F, 0.1F, 0.05F}, {0.9F, 0.7F, 0.05F}, {0.1F, 0.85F, 0.3F}}};
    for (std::size_t i = 0; i < 3; ++i) {
        const double z = bottom_m + 0.85 - 0.3 * static_cast<double>(i);
        m.parts.push_back(ellipsoid(m.class_id, lamp(colors[i][0], colors[i][1], colors[i][2]),
                                    {0.14, 0.0, z}, {0.05, 0.1, 0.1}));
    }
    return m;
}

std::vector<Part> make_tree(Rng& rng) {
    std::vector<Part> parts;
    const double trunk_h = rng.uniform(2.2, 3.8);
    const double r = rng.uniform(0.14, 0.25);
    parts.push_back(frustum(ClassId::kTreeTrunk, mat(0.3F, 0.22F, 0.15F, 0.25F, Pattern::kBark),
                            0.0, 0.0, 0.0, r, 0.7 * r, trunk_h + 0.6));
    const double rx = rng.uniform(1.4, 2.8);
    const double rz = rng.uniform(1.6, 3.0);
    const auto g = static_cast<float>(rng.uniform(0.25, 0.45));
    const Material leaves = mat(0.12F, g, 0.1F, 0.35F, Pattern::kLeaves);
    parts.push_back(ellipsoid(ClassId::kVegetation, leaves, {0.0, 0.0, trunk_h + 0.8 * rz},
                              {rx, rx * rng.uniform(0.85, 1.1), rz}));
    // A second, smaller lobe, so crowns are not perfect ellipsoids.
    const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
    parts.push_back(ellipsoid(ClassId::kVegetation, leaves,
                              {0.5 * rx * std::cos(a), 0.5 * rx * std::sin(a), trunk_h + 1.2 * rz},
                              {0.6 * rx, 0.6 * rx, 0.6 * rz}));
    return parts;
}

std::vector<Part> make_bush(Rng& rng) {
    const double rx = rng.uniform(0.5, 1.3);
    const double rz = rng.uniform(0.4, 0.9);
    const auto g = static_cast<float>(rng.uniform(0.2, 0.4));
    return {ellipsoid(ClassId::kVegetation, mat(0.1F, g, 0.08F, 0.3F, Pattern::kLeaves),
                      {0.0, 0.0, 0.6 * rz}, {rx, rx * rng.uniform(0.7, 1.0), rz})};
}

std::vector<Part> make_building(Rng& rng, double length_m, double depth_m, double height_m) {
    static constexpr std::array<std::array<float, 3>, 5> kWalls{{{0.7F, 0.62F, 0.5F},
                                                                 {0.55F, 0.3F, 0.22F},
                                                                 {0.75F, 0.75F, 0.72F},
                                                                 {0.45F, 0.47F, 0.5F},
                                                                 {0.8F, 0.7F, 0.55F}}};
    const auto& c = kWalls[rng.below(kWalls.size())];
    const Material wall = mat(c[0], c[1], c[2], 0.4F, Pattern::kWindows);
    std::vector<Part> parts;
    parts.push_back(box(ClassId::kBuilding, wall, {0.0, 0.0, 0.5 * height_m},
                        {0.5 * length_m, 0.5 * depth_m, 0.5 * height_m}));
    if (rng.chance(0.4)) {  // a lower front annex (a shop front), so facades are not flat
        const double annex_h = rng.uniform(3.0, 4.5);
        const double annex_l = length_m * rng.uniform(0.4, 0.8);
        parts.push_back(box(ClassId::kBuilding, mat(c[0] * 0.8F, c[1] * 0.8F, c[2] * 0.8F, 0.4F),
                            {0.0, -0.5 * depth_m - 1.0, 0.5 * annex_h},
                            {0.5 * annex_l, 1.0, 0.5 * annex_h}));
    }
    return parts;
}

}  // namespace zopp::synth
