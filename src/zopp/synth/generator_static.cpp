// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <optional>

#include "zopp/synth/generator.hpp"

namespace zopp::synth::detail {

using core::ClassId;

void Generator::make_buildings() {
    const StreetConfig& st = s_.street;
    const double clear = street().cross_half_m() + st.sidewalk_width_m + st.walkable_width_m;
    for (const double side : {-1.0, 1.0}) {
        double x = x_lo_ - 60.0;
        while (x < x_hi_ + 60.0) {
            const double length = rng_.uniform(st.building_length_min_m, st.building_length_max_m);
            const double xk = street().nearest_cross_x(x + 0.5 * length);
            if (street().cross_half_m() > 0.0 && x < xk + clear && x + length > xk - clear) {
                x = std::max(x, xk + clear) + 0.5;
                continue;
            }
            const double depth = rng_.uniform(10.0, 18.0);
            const double height = rng_.uniform(st.building_height_min_m, st.building_height_max_m);
            const double front =
                street().building_zone_y() + 2.0 + rng_.uniform(0.0, st.building_setback_max_m);
            const Pose2 pose{x + 0.5 * length, side * (front + 0.5 * depth),
                             side > 0.0 ? 0.0 : kPi};
            add_stuff(make_building(rng_, length, depth, height), pose);
            x += length + rng_.uniform(0.0, st.building_gap_max_m);
        }
    }
}

void Generator::make_trees_and_bushes() {
    const StreetConfig& st = s_.street;
    const int trees = count(s_.population.trees);
    for (int i = 0; i < trees; ++i) {
        for (int attempt = 0; attempt < 20; ++attempt) {
            const double side = rng_.sign();
            const double x = random_x();
            if (near_cross(x, 2.0)) continue;
            const double y =
                side * (road_half() + st.curb_width_m + 0.5 * st.tree_pit_size_m + 0.2);
            const Pose2 pose{x, y, rng_.uniform(-kPi, kPi)};
            Footprint fp{make_rect(pose, 0.35 + 1.5, 0.35 + 0.3)};
            if (!is_free(fp)) continue;
            taken_.push_back(with_bounds(fp));
            add_stuff(make_tree(rng_), pose);
            w_.street.add_tree_pit(x, y);
            break;
        }
    }
    const int bushes = count(s_.population.bushes);
    for (int i = 0; i < bushes; ++i) {
        const double side = rng_.sign();
        const double x = random_x();
        if (near_cross(x, 1.0)) continue;
        const double y = side * (road_half() + st.sidewalk_width_m + 0.5 * st.walkable_width_m +
                                 rng_.uniform(-0.3, 0.3));
        add_stuff(make_bush(rng_), Pose2{x, y, rng_.uniform(-kPi, kPi)});
    }
}

Pose2 Generator::anchored(const Eigen::Vector2d& at, const Eigen::Vector2d& anchor, double yaw) {
    const double c = std::cos(yaw);
    const double sn = std::sin(yaw);
    return {at.x() - (c * anchor.x() - sn * anchor.y()),
            at.y() - (sn * anchor.x() + c * anchor.y()), yaw};
}

void Generator::make_poles_and_signs() {
    const StreetConfig& st = s_.street;
    const int poles = count(s_.population.poles);
    for (int i = 0; i < poles; ++i) {
        for (int attempt = 0; attempt < 20; ++attempt) {
            const double side = rng_.sign();
            const double x = random_x();
            if (near_cross(x, 1.0)) continue;
            ObjectModel pole = make_lamp_pole(rng_, rng_.uniform(6.5, 9.0), rng_.uniform(1.0, 2.0));
            const double x_pole = pole.parts.front().center.x();
            const double yaw =
                side > 0.0 ? -0.5 * kPi : 0.5 * kPi;  // the arm reaches over the road
            const Pose2 pose =
                anchored({x, side * (road_half() + st.curb_width_m + 0.3)}, {x_pole, 0.0}, yaw);
            if (add_static(std::move(pole), pose, 0.3)) break;
        }
    }
    const int signs = count(s_.population.signs);
    for (int i = 0; i < signs; ++i) {
        for (int attempt = 0; attempt < 20; ++attempt) {
            const double side = rng_.sign();
            const double x = random_x();
            if (near_cross(x, 0.5)) continue;
            const double height = rng_.uniform(2.3, 3.0);
            const double y = side * (road_half() + st.curb_width_m + 0.25);
            ObjectModel post = make_post(height, 0.04);
            if (!add_static(std::move(post), Pose2{x, y, 0.0}, 0.4)) continue;
            // The plate faces the traffic of its side of the street, just in front of the post.
            ObjectModel plate = make_sign_plate(rng_, 0.0);
            const double bottom = height - plate.size.z() + 0.05;
            plate.box_bottom_m = bottom;
            for (Part& part : plate.parts)
                part.center.z() += bottom;
            const double facing = side < 0.0 ? -1.0 : 1.0;  // +x direction the plate faces
            add_static(std::move(plate), Pose2{x + facing * 0.08, y, facing > 0 ? 0.0 : kPi}, 0.0,
                       /*check=*/false);
            break;
        }
    }
}

void Generator::make_traffic_lights() {
    const StreetConfig& st = s_.street;
    if (street().cross_half_m() <= 0.0) return;
    for (double xk = street().nearest_cross_x(x_lo_); xk <= x_hi_;
         xk += st.cross_street_spacing_m) {
        if (xk < x_lo_) continue;
        for (const double d : {1.0, -1.0}) {
            // A corner pole before the intersection, its arm over the lanes of direction d.
            const Eigen::Vector2d at(xk - d * (street().cross_half_m() + 1.2),
                                     -d * (road_half() + 0.6));
            const double arm = road_half() + 0.6 - 0.5 * lanes_half();
            ObjectModel pole = make_lamp_pole(rng_, 6.2, arm);
            pole.parts.pop_back();  // no lamp head on a traffic light pole
            const double x_pole = pole.parts.front().center.x();
            const double pole_yaw = d * 0.5 * kPi;
            add_static(std::move(pole), anchored(at, {x_pole, 0.0}, pole_yaw), 0.3, false);
            const double facing_yaw = d > 0.0 ? kPi : 0.0;  // towards the approaching traffic
            // Overhead lights at 4.7 m: above the LiDAR's field of view at any distance in
            // range, so only the cameras see them.
            for (const double along : {arm - 0.3, 0.55 * arm}) {
                add_static(make_traffic_light(4.7), Pose2{at.x(), at.y() + d * along, facing_yaw},
                           0.0, false);
            }
            // A low light on the pole itself, which the LiDAR does see.
            add_static(make_traffic_light(2.3), Pose2{at.x() - d * 0.32, at.y(), facing_yaw}, 0.0,
                       false);
        }
    }
}

ObjectModel Generator::random_vehicle(bool parked) {
    const PopulationConfig& p = s_.population;
    const double u = rng_.uniform();
    if (u < p.truck_fraction) return make_truck(rng_);
    if (u < p.truck_fraction + p.bus_fraction) {
        return parked ? make_car(rng_) : make_bus(rng_);
    }
    if (u < p.truck_fraction + p.bus_fraction + p.other_vehicle_fraction) {
        return make_other_vehicle(rng_);
    }
    return make_car(rng_);
}

void Generator::make_parked_vehicles() {
    const StreetConfig& st = s_.street;
    if (st.parking_lane_width_m < 2.0) return;
    const int n = count(s_.population.parked_vehicles);
    for (int i = 0; i < n; ++i) {
        for (int attempt = 0; attempt < 20; ++attempt) {
            const double side = rng_.sign();
            ObjectModel model = random_vehicle(true);
            const double x = random_x();
            if (street().in_cross_band(x, 0.5 * model.size.x() + 6.0)) continue;
            const double y =
                side * (road_half() - 0.5 * st.parking_lane_width_m + rng_.uniform(-0.15, 0.15));
            const double yaw = (side < 0.0 ? 0.0 : kPi) + rng_.uniform(-0.04, 0.04);
            if (add_static(std::move(model), Pose2{x, y, yaw}, 0.3)) break;
        }
    }
}

void Generator::make_cones() {
    int n = count(s_.population.cones);
    while (n > 0) {
        const int group = std::min(n, 3 + static_cast<int>(rng_.below(3)));
        const double side = rng_.sign();
        const double x0 = random_x();
        const double y = side * (lanes_half() + 0.35);
        for (int j = 0; j < group; ++j) {
            const double x = x0 + 2.5 * j;
            if (street().in_cross_band(x, 1.0)) continue;
            add_static(make_cone(rng_), Pose2{x, y, rng_.uniform(-kPi, kPi)}, 0.1);
        }
        n -= group;
    }
}

void Generator::make_parked_bicycles() {
    const int n = count(s_.population.parked_bicycles);
    for (int i = 0; i < n; ++i) {
        for (int attempt = 0; attempt < 20; ++attempt) {
            const double side = rng_.sign();
            const double x = random_x();
            if (near_cross(x, 0.5)) continue;
            const double y = side * (road_half() + s_.street.sidewalk_width_m - 0.7);
            const double yaw = rng_.chance(0.5) ? rng_.uniform(-0.3, 0.3) : 0.5 * kPi;
            if (add_static(make_parked_bicycle(rng_), Pose2{x, y, yaw}, 0.15)) break;
        }
    }
}

}  // namespace zopp::synth::detail
