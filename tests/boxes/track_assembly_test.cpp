// SPDX-License-Identifier: MIT
// Tracks from per-point labels (zopp/boxes/track_assembly.hpp): known answers.
#include "zopp/boxes/track_assembly.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace zopp::boxes {
namespace {

ClassVotes votes(std::initializer_list<std::pair<core::ClassId, std::size_t>> v) {
    ClassVotes out{};
    for (const auto& [c, n] : v)
        out[static_cast<std::size_t>(c)] = n;
    return out;
}

TEST(TrackAssembly, ClassIsTheThingMajorityStuffCarriesNoVote) {
    using core::ClassId;
    EXPECT_EQ(track_class(votes({{ClassId::kCar, 30}, {ClassId::kTruck, 10}})), ClassId::kCar);
    // Road points under a pedestrian outnumber it; they do not vote.
    EXPECT_EQ(track_class(votes({{ClassId::kRoad, 90}, {ClassId::kPedestrian, 8}})),
              ClassId::kPedestrian);
    EXPECT_EQ(track_class(votes({{ClassId::kRoad, 90}})), ClassId::kUnlabeled);
}

TEST(TrackAssembly, ARiderWithATenthOfThePointsClaimsItsBicycle) {
    using core::ClassId;
    EXPECT_EQ(track_class(votes({{ClassId::kBicycle, 90}, {ClassId::kBicyclist, 10}})),
              ClassId::kBicyclist);
    EXPECT_EQ(track_class(votes({{ClassId::kBicycle, 91}, {ClassId::kBicyclist, 9}})),
              ClassId::kBicycle);
    EXPECT_EQ(track_class(votes({{ClassId::kMotorcycle, 50}, {ClassId::kMotorcyclist, 6}})),
              ClassId::kMotorcyclist);
}

TEST(TrackAssembly, OneTrackPerInstanceFramesInOrder) {
    const auto id = [](core::ClassId c) { return static_cast<std::uint16_t>(c); };
    std::vector<FrameInstances> frames;
    for (std::size_t f = 0; f < 3; ++f) {
        const std::vector<core::PointXYZI> cloud = {
            {1.0F, 0.0F, 0.0F, 0.0F}, {2.0F, 0.0F, 0.0F, 0.0F}, {3.0F, 0.0F, 0.0F, 0.0F}};
        std::vector<core::PointLabel> labels = {{id(core::ClassId::kCar), 0, 7},
                                                {id(core::ClassId::kRoad), 0, 0},
                                                {id(core::ClassId::kRoad), 0, 9}};
        if (f == 1) labels[0].instance_id = 0;  // track 7 unseen in frame 1
        frames.push_back(group_instances(cloud, labels));
    }
    const AssembledTracks a = assemble_tracks(frames);
    ASSERT_EQ(a.tracks.size(), 1U);
    EXPECT_EQ(a.tracks[0].id, 7U);
    EXPECT_EQ(a.tracks[0].class_id, core::ClassId::kCar);
    ASSERT_EQ(a.tracks[0].frames.size(), 2U);
    EXPECT_EQ(a.tracks[0].frames[0].frame, 0U);
    EXPECT_EQ(a.tracks[0].frames[1].frame, 2U);
    EXPECT_DOUBLE_EQ(a.tracks[0].frames[1].points[0].x(), 1.0);
    EXPECT_EQ(a.stuff_instances, 1U);  // instance 9 on road points only
    EXPECT_EQ(a.object_points, 5U);
    EXPECT_TRUE(frames[0].objects.empty());  // moved into the tracks
}

}  // namespace
}  // namespace zopp::boxes
