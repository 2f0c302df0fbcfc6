// SPDX-License-Identifier: MIT
#include "zopp/render/palette.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::render {
namespace {

Rgb hsv(double h, double s, double v) {
    const double c = v * s;
    const double hp = std::fmod(h, 1.0) * 6.0;
    const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
    double r = 0, g = 0, b = 0;
    if (hp < 1)
        r = c, g = x;
    else if (hp < 2)
        r = x, g = c;
    else if (hp < 3)
        g = c, b = x;
    else if (hp < 4)
        g = x, b = c;
    else if (hp < 5)
        r = x, b = c;
    else
        r = c, b = x;
    const double m = v - c;
    auto to8 = [&](double u) {
        return static_cast<std::uint8_t>(std::clamp((u + m) * 255.0, 0.0, 255.0));
    };
    return {to8(r), to8(g), to8(b)};
}

}  // namespace

Rgb class_color(core::ClassId id) {
    using core::ClassId;
    switch (id) {
        case ClassId::kCar:
            return {30, 120, 255};
        case ClassId::kTruck:
            return {0, 60, 200};
        case ClassId::kBus:
            return {120, 60, 255};
        case ClassId::kOtherVehicle:
            return {80, 180, 255};
        case ClassId::kMotorcyclist:
            return {255, 0, 200};
        case ClassId::kBicyclist:
            return {255, 60, 120};
        case ClassId::kPedestrian:
            return {255, 30, 30};
        case ClassId::kSign:
            return {255, 220, 0};
        case ClassId::kTrafficLight:
            return {255, 150, 0};
        case ClassId::kPole:
            return {200, 200, 80};
        case ClassId::kConstructionCone:
            return {255, 110, 40};
        case ClassId::kBicycle:
            return {180, 60, 140};
        case ClassId::kMotorcycle:
            return {150, 0, 150};
        case ClassId::kBuilding:
            return {150, 120, 100};
        case ClassId::kVegetation:
            return {60, 150, 50};
        case ClassId::kTreeTrunk:
            return {120, 80, 40};
        case ClassId::kCurb:
            return {200, 200, 200};
        case ClassId::kRoad:
            return {90, 90, 100};
        case ClassId::kLaneMarker:
            return {240, 240, 240};
        case ClassId::kOtherGround:
            return {130, 110, 90};
        case ClassId::kWalkable:
            return {160, 150, 120};
        case ClassId::kSidewalk:
            return {190, 130, 170};
        case ClassId::kBarrier:
            return {255, 200, 120};
        case ClassId::kUnlabeled:
            break;
    }
    return {60, 60, 60};
}

Rgb instance_color(std::uint32_t id) {
    if (id == 0) return {128, 128, 128};
    return hsv(0.618033988749895 * static_cast<double>(id), 0.75, 1.0);
}

Rgb depth_color(double depth_m, double max_m) {
    const double t = std::clamp(depth_m / std::max(max_m, 1e-6), 0.0, 1.0);
    return hsv(0.67 * t, 0.9, 1.0);  // red (near) -> blue (far)
}

}  // namespace zopp::render
