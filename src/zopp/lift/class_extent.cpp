// SPDX-License-Identifier: MIT
#include "zopp/lift/class_extent.hpp"

namespace zopp::lift {

// Sources (docs/lift.md gives them in full):
// - pedestrian: stature above 2.1 m is below one in 10^5 adults (NCD-RisC 2016 height data:
//   tallest national male means 1.83 m, SD about 7 cm); footprint with a bag, a pram or arms out
//   1.5 m.
// - car: passenger cars and vans under 3.5 t are at most 6.0 m long, 2.1 m wide (without mirrors)
//   and 2.2 m tall with a roof load; diagonal 6.4 m.
// - truck: EU Directive 96/53/EC height 4.0 m, US trucks 4.1-4.3 m (13'6"-14'); a US tractor
//   with a 53 ft trailer about 22 m long, 2.6 m wide: 4.3 m, diagonal 23 m.
// - bus, other vehicle: double-deckers 4.4 m (UK), bi-articulated buses 24.5 m: 4.6 m, 25 m.
// - motorcycle(ist): 2.6 m long, a seated rider under 2.0 m.
// - bicycle, bicyclist: tandems and cargo bikes 2.5 m long, a rider standing on the pedals under
//   2.2 m; diagonal 2.7 m.
// - construction cone: cones 0.3-1.0 m, delineator posts 1.2 m.
// - barrier: jersey and water-filled barriers 0.8-1.2 m tall, one element up to 6 m long; 1.5 m
//   and 6 m.
ClassExtent max_class_extent(core::ClassId id) {
    using core::ClassId;
    switch (id) {
        case ClassId::kPedestrian:
            return {2.1, 1.5};
        case ClassId::kCar:
            return {2.2, 6.4};
        case ClassId::kTruck:
            return {4.3, 23.0};
        case ClassId::kBus:
        case ClassId::kOtherVehicle:
            return {4.6, 25.0};
        case ClassId::kMotorcyclist:
        case ClassId::kMotorcycle:
            return {2.0, 2.8};
        case ClassId::kBicyclist:
        case ClassId::kBicycle:
            return {2.2, 2.7};
        case ClassId::kConstructionCone:
            return {1.2, 1.0};
        case ClassId::kBarrier:
            return {1.5, 6.0};
        default:
            return {};
    }
}

}  // namespace zopp::lift
