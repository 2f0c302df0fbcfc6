// SPDX-License-Identifier: MIT
#include "zopp/core/taxonomy.hpp"

#include <gtest/gtest.h>

namespace zopp::core {
namespace {

TEST(Taxonomy, IdsOnDiskAreDesignOrder) {
    EXPECT_EQ(static_cast<int>(ClassId::kUnlabeled), 0);
    EXPECT_EQ(static_cast<int>(ClassId::kCar), 1);
    EXPECT_EQ(static_cast<int>(ClassId::kPedestrian), 7);
    EXPECT_EQ(static_cast<int>(ClassId::kMotorcycle), 13);
    EXPECT_EQ(static_cast<int>(ClassId::kBuilding), 14);
    EXPECT_EQ(static_cast<int>(ClassId::kSidewalk), 22);
    // Appended after the stuff classes, so every id written before it keeps its meaning.
    EXPECT_EQ(static_cast<int>(ClassId::kBarrier), 23);
    EXPECT_EQ(labeled_classes().size(), 23U);
}

TEST(Taxonomy, NamesRoundTrip) {
    for (const ClassId id : labeled_classes()) {
        EXPECT_EQ(class_from_name(class_name(id)), id);
        EXPECT_EQ(class_from_id(static_cast<unsigned>(id)), id);
    }
    EXPECT_EQ(class_name(ClassId::kTrafficLight), "traffic_light");
    EXPECT_EQ(class_name(ClassId::kConstructionCone), "construction_cone");
    EXPECT_FALSE(class_from_name("Car").has_value());
    EXPECT_EQ(class_name(ClassId::kBarrier), "barrier");
    EXPECT_EQ(class_from_id(23), ClassId::kBarrier);
    EXPECT_FALSE(class_from_id(24).has_value());
}

TEST(Taxonomy, ThingsAndGroups) {
    EXPECT_TRUE(is_thing(ClassId::kCar));
    EXPECT_TRUE(is_thing(ClassId::kMotorcycle));
    EXPECT_FALSE(is_thing(ClassId::kBuilding));
    EXPECT_FALSE(is_thing(ClassId::kSidewalk));
    EXPECT_TRUE(is_thing(ClassId::kBarrier));
    EXPECT_EQ(detection_group(ClassId::kBarrier), "barrier");  // its own evaluation group
    EXPECT_FALSE(is_thing(ClassId::kUnlabeled));
    EXPECT_EQ(detection_group(ClassId::kTruck), "vehicle");
    EXPECT_EQ(detection_group(ClassId::kOtherVehicle), "vehicle");
    EXPECT_EQ(detection_group(ClassId::kBicycle), "cyclist");
    EXPECT_EQ(detection_group(ClassId::kBicyclist), "cyclist");
    EXPECT_EQ(detection_group(ClassId::kPedestrian), "pedestrian");
    EXPECT_EQ(detection_group(ClassId::kSign), "sign");
    EXPECT_EQ(detection_group(ClassId::kMotorcyclist), "motorcyclist");
    EXPECT_EQ(detection_group(ClassId::kRoad), "");
}

}  // namespace
}  // namespace zopp::core
