// SPDX-License-Identifier: MIT
// Object shapes, built from primitives in the object's own frame: x forward, y left, z up, the
// origin on the ground under the centre of the box (box centre (0, 0, box_bottom_m + h/2)).
// Every part lies inside the box by construction, which the tests check through the LiDAR.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "zopp/core/taxonomy.hpp"
#include "zopp/synth/primitive.hpp"
#include "zopp/synth/rng.hpp"

namespace zopp::synth {

/// One primitive of an object, in the object frame.
struct Part {
    Shape shape = Shape::kBox;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< frusta: the base centre
    Eigen::Vector3d half = Eigen::Vector3d::Ones();
    double yaw_rad = 0.0;
    core::ClassId class_id = core::ClassId::kUnlabeled;
    Material material;
    double swing_m = 0.0;  ///< walking: x offset amplitude (legs, arms), 0 for rigid parts
    double swing_phase_rad = 0.0;
};

/// An object: its class (a rider and bicycle together are a bicyclist), its box size (length,
/// width, height) and its parts.
struct ObjectModel {
    core::ClassId class_id = core::ClassId::kUnlabeled;
    Eigen::Vector3d size = Eigen::Vector3d::Ones();
    double box_bottom_m = 0.0;  ///< height of the box's bottom (signs, lights hang in the air)
    std::vector<Part> parts;
};

[[nodiscard]] ObjectModel make_car(Rng& rng);
[[nodiscard]] ObjectModel make_truck(Rng& rng);
[[nodiscard]] ObjectModel make_bus(Rng& rng);
[[nodiscard]] ObjectModel make_other_vehicle(Rng& rng);
/// walking: the box is long enough for the swinging legs.
[[nodiscard]] ObjectModel make_pedestrian(Rng& rng, bool walking);
/// A bicyclist: rider parts have class bicyclist, the bicycle's parts class bicycle.
[[nodiscard]] ObjectModel make_cyclist(Rng& rng);
/// A motorcyclist: rider parts motorcyclist, the motorcycle's parts motorcycle.
[[nodiscard]] ObjectModel make_motorcyclist(Rng& rng);
[[nodiscard]] ObjectModel make_parked_bicycle(Rng& rng);
[[nodiscard]] ObjectModel make_cone(Rng& rng);
/// A street lamp: a pole with an arm reaching arm_m along +x.
[[nodiscard]] ObjectModel make_lamp_pole(Rng& rng, double height_m, double arm_m);
/// A sign post (class pole) of the given height.
[[nodiscard]] ObjectModel make_post(double height_m, double radius_m);
/// A sign plate facing +x, its bottom at bottom_m above the ground.
[[nodiscard]] ObjectModel make_sign_plate(Rng& rng, double bottom_m);
/// A traffic light housing facing +x, its bottom at bottom_m.
[[nodiscard]] ObjectModel make_traffic_light(double bottom_m);

/// Stuff (no instance): a tree (trunk + crown), a bush, a building of the given footprint.
[[nodiscard]] std::vector<Part> make_tree(Rng& rng);
[[nodiscard]] std::vector<Part> make_bush(Rng& rng);
[[nodiscard]] std::vector<Part> make_building(Rng& rng,
                                              double length_m,
                                              double depth_m,
                                              double height_m);

}  // namespace zopp::synth
