// SPDX-License-Identifier: MIT
#include "zopp/synth/street.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::synth {
namespace {

using core::ClassId;

// fmod into [0, period).
double wrap(double x, double period) {
    const double r = std::fmod(x, period);
    return r < 0.0 ? r + period : r;
}

}  // namespace

StreetLayout::StreetLayout(const StreetConfig& config)
    : config_(config),
      road_half_m_(config.lanes_per_direction * config.lane_width_m + config.parking_lane_width_m),
      cross_half_m_(0.5 * config.cross_street_width_m) {}

double StreetLayout::lane_center_y(int direction, int lane) const {
    const double offset = (lane + 0.5) * config_.lane_width_m;
    return direction > 0 ? -offset : offset;
}

double StreetLayout::nearest_cross_x(double x) const {
    const double k =
        std::round((x - config_.first_cross_street_m) / config_.cross_street_spacing_m);
    return config_.first_cross_street_m + k * config_.cross_street_spacing_m;
}

double StreetLayout::building_zone_y() const {
    return road_half_m_ + config_.sidewalk_width_m + config_.walkable_width_m;
}

bool StreetLayout::in_cross_band(double x, double margin_m) const {
    return cross_half_m_ > 0.0 && std::abs(x - nearest_cross_x(x)) < cross_half_m_ + margin_m;
}

bool StreetLayout::in_road(double x, double y) const {
    return std::abs(y) < road_half_m_ || in_cross_band(x);
}

double StreetLayout::height_m(double x, double y) const {
    return in_road(x, y) ? 0.0 : config_.curb_height_m;
}

void StreetLayout::add_tree_pit(double x, double y) {
    const auto at = std::lower_bound(tree_pits_.begin(), tree_pits_.end(), x,
                                     [](const Eigen::Vector2d& p, double v) { return p.x() < v; });
    tree_pits_.insert(at, Eigen::Vector2d(x, y));
}

bool StreetLayout::in_tree_pit(double x, double y) const {
    const double half = 0.5 * config_.tree_pit_size_m;
    auto it = std::lower_bound(tree_pits_.begin(), tree_pits_.end(), x - half,
                               [](const Eigen::Vector2d& p, double v) { return p.x() < v; });
    for (; it != tree_pits_.end() && it->x() <= x + half; ++it) {
        if (std::abs(it->y() - y) <= half) return true;
    }
    return false;
}

bool StreetLayout::is_marker(double x, double y, bool& yellow) const {
    const double w = config_.lane_marker_width_m;
    const double lw = config_.lane_width_m;
    const double ay = std::abs(y);
    const double dx = x - nearest_cross_x(x);
    yellow = false;
    if (std::abs(dx) < cross_half_m_) {
        if (ay < road_half_m_) return false;  // the intersection itself: no paint
        // Cross street: a dashed centre line.
        return std::abs(dx) < 0.5 * w && wrap(y, 9.0) < 3.0;
    }
    // Crosswalk stripes just outside the intersection, stop lines before them.
    const double lanes_half = config_.lanes_per_direction * lw;
    if (cross_half_m_ > 0.0) {
        const double out = std::abs(dx) - cross_half_m_;
        if (out > 1.0 && out < 4.0 && ay < road_half_m_ - 0.3) return wrap(ay, 1.0) < 0.5;
        const bool approaching = (dx < 0.0 && y < 0.0) || (dx > 0.0 && y > 0.0);
        if (approaching && out > 4.5 && out < 4.5 + 0.4 && ay < lanes_half) return true;
    }
    // Double yellow centre line.
    if (ay > 0.05 && ay < 0.05 + w) {
        yellow = true;
        return true;
    }
    // Solid edge line between the driving lanes and the parking lane.
    if (std::abs(ay - lanes_half) < 0.5 * w) return true;
    // Dashed lane dividers: 3 m painted, 9 m gap.
    for (int k = 1; k < config_.lanes_per_direction; ++k) {
        if (std::abs(ay - k * lw) < 0.5 * w && wrap(x, 12.0) < 3.0) return true;
    }
    return false;
}

ClassId StreetLayout::ground_class(double x, double y) const {
    if (in_road(x, y)) {
        bool yellow = false;
        return is_marker(x, y, yellow) ? ClassId::kLaneMarker : ClassId::kRoad;
    }
    const double d_main = std::abs(y) - road_half_m_;
    const double d_cross =
        cross_half_m_ > 0.0 ? std::abs(x - nearest_cross_x(x)) - cross_half_m_ : 1e300;
    const double d = std::min(d_main, d_cross);
    if (d < config_.curb_width_m) return ClassId::kCurb;
    if (d < config_.sidewalk_width_m) {
        return in_tree_pit(x, y) ? ClassId::kOtherGround : ClassId::kSidewalk;
    }
    return ClassId::kWalkable;
}

Material StreetLayout::ground_material(double x, double y, ClassId class_id) const {
    Material m;
    switch (class_id) {
        case ClassId::kLaneMarker: {
            bool yellow = false;
            (void)is_marker(x, y, yellow);
            m.albedo = yellow ? std::array{0.85F, 0.7F, 0.15F} : std::array{0.88F, 0.88F, 0.86F};
            m.reflectance = 0.75F;  // retroreflective paint
            break;
        }
        case ClassId::kRoad:
            m.albedo = {0.22F, 0.22F, 0.23F};
            m.reflectance = 0.12F;
            break;
        case ClassId::kCurb:
            m.albedo = {0.62F, 0.61F, 0.58F};
            m.reflectance = 0.35F;
            break;
        case ClassId::kSidewalk:
            m.albedo = {0.52F, 0.5F, 0.47F};
            m.reflectance = 0.3F;
            m.pattern = Pattern::kStripes;  // paving slabs
            break;
        case ClassId::kOtherGround:
            m.albedo = {0.33F, 0.25F, 0.17F};
            m.reflectance = 0.2F;
            break;
        default:  // walkable
            m.albedo = {0.45F, 0.43F, 0.38F};
            m.reflectance = 0.25F;
            break;
    }
    return m;
}

std::optional<GroundHit> StreetLayout::intersect(const Ray& ray, double t_min, double t_max) const {
    const Eigen::Vector3d& o = ray.origin;
    const Eigen::Vector3d& d = ray.direction;
    const double hc = config_.curb_height_m;
    std::optional<GroundHit> best;
    auto offer = [&](double t, const Eigen::Vector3d& normal) {
        if (t > t_min && t < t_max && (!best || t < best->t)) best = GroundHit{t, normal};
    };
    if (std::abs(d.z()) > 1e-12) {
        // Road plane z = 0, valid inside the road region; kerb-top plane z = hc, valid outside.
        const double t0 = -o.z() / d.z();
        if (d.z() < 0.0) {
            const Eigen::Vector3d p = o + t0 * d;
            if (in_road(p.x(), p.y())) offer(t0, Eigen::Vector3d::UnitZ());
            const double t1 = (hc - o.z()) / d.z();
            const Eigen::Vector3d q = o + t1 * d;
            if (!in_road(q.x(), q.y())) offer(t1, Eigen::Vector3d::UnitZ());
        }
    }
    // Curb faces (vertical, facing the road), crossed only while 0 <= z <= hc.
    if (hc > 0.0) {
        double ta = t_min;
        double tb = t_max;
        if (std::abs(d.z()) > 1e-12) {
            double a = (0.0 - o.z()) / d.z();
            double b = (hc - o.z()) / d.z();
            if (a > b) std::swap(a, b);
            ta = std::max(ta, a);
            tb = std::min(tb, b);
        } else if (o.z() < 0.0 || o.z() > hc) {
            ta = tb;
        }
        if (ta < tb) {
            // Main-road curbs: y = +-road_half, outside the cross bands.
            for (const double side : {-1.0, 1.0}) {
                if (std::abs(d.y()) < 1e-12) break;
                const double t = (side * road_half_m_ - o.y()) / d.y();
                if (t < ta || t > tb) continue;
                const Eigen::Vector3d p = o + t * d;
                if (in_cross_band(p.x())) continue;
                if (side * d.y() > 0.0) offer(t, Eigen::Vector3d(0.0, -side, 0.0));
            }
            // Cross-street curbs: x = x_k +- cross_half, outside the main road.
            if (cross_half_m_ > 0.0 && std::abs(d.x()) > 1e-12) {
                const double xa = o.x() + ta * d.x();
                const double xb = o.x() + std::min(tb, ta + 1e4) * d.x();
                const double spacing = config_.cross_street_spacing_m;
                const double first = config_.first_cross_street_m;
                const double k0 = std::floor((std::min(xa, xb) - first) / spacing) - 1.0;
                const double k1 = std::ceil((std::max(xa, xb) - first) / spacing) + 1.0;
                for (double k = k0; k <= k1 && k - k0 < 64.0; k += 1.0) {
                    const double xk = first + k * spacing;
                    for (const double side : {-1.0, 1.0}) {
                        const double face = xk + side * cross_half_m_;
                        const double t = (face - o.x()) / d.x();
                        if (t < ta || t > tb) continue;
                        const Eigen::Vector3d p = o + t * d;
                        if (std::abs(p.y()) < road_half_m_) continue;
                        // The face looks into the cross street (towards x_k).
                        if (side * d.x() > 0.0) offer(t, Eigen::Vector3d(-side, 0.0, 0.0));
                    }
                }
            }
        }
    }
    if (best) {
        const Eigen::Vector3d p = o + best->t * d;
        if (std::abs(best->normal.z()) < 0.5) {
            best->class_id = ClassId::kCurb;
        } else {
            best->class_id = ground_class(p.x(), p.y());
        }
    }
    return best;
}

}  // namespace zopp::synth
