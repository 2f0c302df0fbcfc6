// SPDX-License-Identifier: MIT
// The building blocks of the synthetic object models (objects.hpp): materials, primitive parts,
// and the parts several models share (wheels, lamps, a rider, a bicycle). Internal to
// zopp::synth: objects_vehicles.cpp, objects_people.cpp and objects_street.cpp use them.
#pragma once

#include "zopp/synth/objects.hpp"

namespace zopp::synth::detail {

using core::ClassId;

Material mat(float r, float g, float b, float reflectance, Pattern pattern = Pattern::kPlain);

Part box(ClassId c, const Material& m, Eigen::Vector3d center, Eigen::Vector3d half);

Part ellipsoid(ClassId c, const Material& m, Eigen::Vector3d center, Eigen::Vector3d radii);

Part frustum(ClassId c,
             const Material& m,
             double x,
             double y,
             double z0,
             double r_bottom,
             double r_top,
             double height);

/// Vehicle paints: a few common colours, some dark, some bright.
Material paint(Rng& rng);

Material glass();

Material tyre();

Material lamp(float r, float g, float b);

Material clothes(Rng& rng);

Material skin(Rng& rng);

/// Four wheels of radius r at the given axle x positions, flush with the box sides.
void add_wheels(ObjectModel& m, double r, double axle_x_front, double axle_x_rear, double width);

/// Head and tail lamps on the body's front and rear faces.
void add_lamps(ObjectModel& m, double length, double width, double z);

/// A rider seated at x_seat, seat height z_seat, reaching forward to the handlebar.
void add_rider(ObjectModel& m, Rng& rng, ClassId rider, double x_seat, double z_seat, bool helmet);

void add_bicycle(ObjectModel& m, Rng& rng, ClassId bike);

}  // namespace zopp::synth::detail
