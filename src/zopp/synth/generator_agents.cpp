// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <optional>

#include "zopp/synth/generator.hpp"

namespace zopp::synth::detail {

using core::ClassId;

double Generator::sidewalk_y(double side) {
    const StreetConfig& st = s_.street;
    return side * (road_half() + st.curb_width_m + 0.5 +
                   rng_.uniform(0.0, std::max(0.0, st.sidewalk_width_m - st.curb_width_m - 1.0)));
}

void Generator::make_pedestrians(bool walking) {
    const PopulationConfig& p = s_.population;
    const double share = walking ? 1.0 - p.standing_fraction : p.standing_fraction;
    const int n = count(p.pedestrians * share);
    for (int i = 0; i < n; ++i) {
        for (int attempt = 0; attempt < 30; ++attempt) {
            const double side = rng_.sign();
            if (!walking) {
                const Pose2 pose{random_x(), sidewalk_y(side), rng_.uniform(-kPi, kPi)};
                if (add_static(make_pedestrian(rng_, false), pose, 0.2)) break;
                continue;
            }
            const double d = rng_.sign();
            SpeedProfile profile;
            profile.speed_mps = rng_.uniform(1.0, 1.6);
            profile.brake_mps2 = 1.5;
            profile.accel_mps2 = 1.0;
            const bool crossing = rng_.chance(p.crossing_fraction);
            if (!crossing && rng_.chance(p.stopping_fraction)) stop_or_start(profile);
            const double y = sidewalk_y(side);
            Pose2 start{random_x(), y, d > 0.0 ? 0.0 : kPi};
            Path path(start);
            if (crossing) {
                // Walk, turn towards the road, cross it, turn back and walk on.
                double x_cross = random_x();
                if (rng_.chance(0.5) && street().cross_half_m() > 0.0) {
                    const double xk = street().nearest_cross_x(x_cross);
                    x_cross = xk + rng_.sign() * (street().cross_half_m() + 2.5);
                }
                const double walk = profile.speed_mps * rng_.uniform(0.1, 0.5) * duration_s_;
                start.x = x_cross - d * (walk + 1.0);
                path = Path(start);
                const double sigma = -side * d;
                path.straight(walk).turn(sigma * 0.5 * kPi, 1.0);
                path.straight(2.0 * std::abs(y) - 2.0).turn(-sigma * 0.5 * kPi, 1.0);
            }
            path.straight(1000.0);
            auto states = drive(path, profile, true);
            if (add_agent(make_pedestrian(rng_, true), std::move(states),
                          core::MotionState::kDynamic, 0.25)) {
                break;
            }
        }
    }
}

std::optional<double> Generator::turn_radius(double lane_y, double half_width) const {
    const double ch = street().cross_half_m();
    const double e = road_half() - std::abs(lane_y);  // lane centre to curb
    for (double r = 4.0; r <= 25.0; r += 0.5) {
        const Eigen::Vector2d delta(r - 0.5 * ch, r - e);
        if (delta.norm() < r - half_width - 0.4) return r;
    }
    return std::nullopt;
}

void Generator::make_moving_vehicles() {
    const PopulationConfig& p = s_.population;
    const int n = count(p.moving_vehicles);
    // With enough traffic, the first three are a truck, a bus and an other_vehicle (where
    // their fractions allow them), so every vehicle class appears; the rest are drawn.
    std::vector<ObjectModel (*)(Rng&)> first;
    if (n >= 6) {
        if (p.truck_fraction > 0.0) first.push_back(&make_truck);
        if (p.bus_fraction > 0.0) first.push_back(&make_bus);
        if (p.other_vehicle_fraction > 0.0) first.push_back(&make_other_vehicle);
    }
    for (int i = 0; i < n; ++i) {
        for (int attempt = 0; attempt < 30; ++attempt) {
            const auto k = static_cast<std::size_t>(i);
            // The guaranteed ones start near the ego's drive, so that they are seen.
            near_ego_ = k < first.size();
            ObjectModel model = near_ego_ ? first[k](rng_) : random_vehicle(false);
            const bool placed = try_drive(std::move(model), 0.5, false);
            near_ego_ = false;
            if (placed) break;
        }
    }
}

void Generator::make_two_wheelers(bool motor) {
    const int n = count(motor ? s_.population.motorcyclists : s_.population.cyclists);
    for (int i = 0; i < n; ++i) {
        for (int attempt = 0; attempt < 30; ++attempt) {
            ObjectModel model = motor ? make_motorcyclist(rng_) : make_cyclist(rng_);
            near_ego_ = i == 0;  // the first one is seen, so every class appears
            const bool placed = try_drive(std::move(model), 0.4, !motor);
            near_ego_ = false;
            if (placed) break;
        }
    }
}

bool Generator::try_drive(ObjectModel model, double margin, bool bicycle) {
    const PopulationConfig& p = s_.population;
    const StreetConfig& st = s_.street;
    const double d = rng_.chance(p.oncoming_fraction) ? -1.0 : 1.0;
    const int lanes = st.lanes_per_direction;
    int lane = static_cast<int>(rng_.below(static_cast<std::uint64_t>(lanes)));
    double y = street().lane_center_y(static_cast<int>(d), lane);
    SpeedProfile profile;
    if (bicycle) {
        lane = lanes - 1;
        y = -d * (lanes_half() - 0.9);
        profile.speed_mps = rng_.uniform(3.5, 7.0);
    } else {
        profile.speed_mps = rng_.uniform(p.vehicle_speed_min_mps, p.vehicle_speed_max_mps);
    }
    const double yaw0 = d > 0.0 ? 0.0 : kPi;
    const double u = rng_.uniform();
    const bool turning = !bicycle && u < p.turning_fraction && street().cross_half_m() > 2.0;
    const bool changing =
        !bicycle && !turning && u < p.turning_fraction + p.lane_change_fraction && lanes >= 2;
    if (!turning && rng_.chance(p.stopping_fraction)) stop_or_start(profile);
    Path path(Pose2{random_x(), y, yaw0});
    if (turning) {
        const auto radius = turn_radius(y, 0.5 * model.size.y());
        if (!radius) return false;
        // At the cross street nearest to (a random point of) the ego's drive, to be seen.
        const double xk = street().nearest_cross_x(rng_.uniform(-20.0, ego_end_x_ + 40.0));
        const double x_arc = xk - d * 0.5 * street().cross_half_m() - d * *radius;
        const double before = profile.speed_mps * rng_.uniform(0.15, 0.85) * duration_s_;
        path = Path(Pose2{x_arc - d * before, y, yaw0});
        path.straight(before).turn(-0.5 * kPi, *radius);
    } else if (changing) {
        const bool outward = lane + 1 < lanes;  // away from the centre line: to the right
        const double theta = 0.2;
        const double radius = st.lane_width_m / (2.0 * (1.0 - std::cos(theta)));
        const double before = profile.speed_mps * rng_.uniform(0.1, 0.6) * duration_s_;
        const double sign = outward ? -1.0 : 1.0;
        path.straight(before).turn(sign * theta, radius).turn(-sign * theta, radius);
    }
    path.straight(2000.0);
    auto states = drive(path, profile, false);
    return add_agent(std::move(model), std::move(states), core::MotionState::kDynamic, margin);
}

}  // namespace zopp::synth::detail
