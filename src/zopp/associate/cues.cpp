// SPDX-License-Identifier: MIT
#include "zopp/associate/cues.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace zopp::associate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Wraps into [0, 2 pi).
double wrap_positive(double a) {
    a = std::fmod(a, 2.0 * kPi);
    return a < 0.0 ? a + 2.0 * kPi : a;
}

// Wraps into (-pi, pi].
double wrap_signed(double a) {
    a = wrap_positive(a);
    return a > kPi ? a - 2.0 * kPi : a;
}

std::size_t shared_count(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
    std::size_t shared = 0;
    auto i = a.begin();
    auto j = b.begin();
    while (i != a.end() && j != b.end()) {
        if (*i < *j) {
            ++i;
        } else if (*j < *i) {
            ++j;
        } else {
            ++shared;
            ++i;
            ++j;
        }
    }
    return shared;
}

bool vehicle(core::ClassId c) {
    return c == core::ClassId::kCar || c == core::ClassId::kTruck || c == core::ClassId::kBus ||
           c == core::ClassId::kOtherVehicle;
}
bool two_wheeler(core::ClassId c) {
    return c == core::ClassId::kBicycle || c == core::ClassId::kMotorcycle ||
           c == core::ClassId::kBicyclist || c == core::ClassId::kMotorcyclist;
}

}  // namespace

namespace detail {

double combine(const AssociationConfig& config, const Cues& cues) {
    double sum =
        config.appearance_weight * cues.appearance + config.location_weight * cues.location;
    double weight = config.appearance_weight + config.location_weight;
    if (config.method == Method::k3d && cues.overlap >= 0.0) {
        sum += config.overlap_weight * cues.overlap;
        weight += config.overlap_weight;
    }
    return weight > 0.0 ? sum / weight : 0.0;
}

// The 3D cue of two observations (of the same frame if same_frame, so point indices compare).
double overlap_cue(const AssociationConfig& config,
                   const Observation& a,
                   const Observation& b,
                   bool same_frame,
                   double distance_scale_m) {
    const auto min_points = static_cast<std::size_t>(std::max(1, config.min_points));
    if (a.points.size() < min_points || b.points.size() < min_points) return -1.0;
    double cue = 0.0;
    if (same_frame) {
        const double fraction = static_cast<double>(shared_count(a.points, b.points)) /
                                static_cast<double>(std::min(a.points.size(), b.points.size()));
        cue = std::min(1.0, fraction / std::max(1e-9, config.overlap_full));
    }
    const double distance = (a.median_world - b.median_world).norm();
    cue = std::max(cue, std::max(0.0, 1.0 - distance / std::max(1e-9, distance_scale_m)));
    return cue;
}

}  // namespace detail

bool compatible_classes(core::ClassId a, core::ClassId b) {
    return a == b || (vehicle(a) && vehicle(b)) || (two_wheeler(a) && two_wheeler(b));
}

double appearance_similarity(std::span<const float> a, std::span<const float> b) {
    if (a.empty() || b.empty() || a.size() != b.size()) return 0.5;
    double dot = 0.0;
    double na = 0.0;
    double nb = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        dot += static_cast<double>(a[i]) * b[i];
        na += static_cast<double>(a[i]) * a[i];
        nb += static_cast<double>(b[i]) * b[i];
    }
    if (na <= 0.0 || nb <= 0.0) return 0.5;
    return std::max(0.0, dot / std::sqrt(na * nb));
}

double location_similarity(const Observation& a, const Observation& b, double scale_rad) {
    const double half_a = 0.5 * wrap_positive(a.azimuth_left_rad - a.azimuth_right_rad);
    const double half_b = 0.5 * wrap_positive(b.azimuth_left_rad - b.azimuth_right_rad);
    const double centre_a = a.azimuth_right_rad + half_a;
    const double centre_b = b.azimuth_right_rad + half_b;
    const double gap = std::max(0.0, std::abs(wrap_signed(centre_a - centre_b)) - half_a - half_b);
    return std::max(0.0, 1.0 - gap / std::max(1e-9, scale_rad));
}

}  // namespace zopp::associate
