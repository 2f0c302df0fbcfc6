// SPDX-License-Identifier: MIT
#include "zopp/synth/object_parts.hpp"

#include <algorithm>
#include <array>

namespace zopp::synth::detail {

Material mat(float r, float g, float b, float reflectance, Pattern pattern) {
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

}  // namespace zopp::synth::detail
