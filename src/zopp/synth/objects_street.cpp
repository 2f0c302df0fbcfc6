// SPDX-License-Identifier: MIT
// The synthetic object models (objects.hpp). Street furniture and stuff: cone, pole, post, sign,
// traffic light, tree, bush, building.
#include <algorithm>
#include <array>
#include <numbers>

#include "zopp/synth/object_parts.hpp"
#include "zopp/synth/objects.hpp"

namespace zopp::synth {

using namespace detail;  // the parts and materials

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
