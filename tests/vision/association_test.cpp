// SPDX-License-Identifier: MIT
// Multi-view association on hand-made tracks with known answers.
#include "zopp/associate/association.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

namespace {

using zopp::associate::AssociationConfig;
using zopp::associate::Method;
using zopp::associate::Observation;
using zopp::associate::TrackObservations;
using zopp::core::ClassId;

std::vector<float> unit(int axis, float mix = 0.0F) {
    std::vector<float> v(8, 0.0F);
    v[static_cast<std::size_t>(axis)] = 1.0F;
    v[7] += mix;
    return v;
}

// A track seen in frames [first, last] at a fixed azimuth extent (degrees).
TrackObservations track(std::size_t camera,
                        std::uint16_t id,
                        ClassId c,
                        std::vector<float> e,
                        std::uint32_t first,
                        std::uint32_t last,
                        double left_deg,
                        double right_deg) {
    TrackObservations t;
    t.camera = camera;
    t.id = id;
    t.class_id = c;
    t.embedding = std::move(e);
    for (std::uint32_t f = first; f <= last; ++f) {
        Observation o;
        o.frame = f;
        o.azimuth_left_rad = left_deg * M_PI / 180.0;
        o.azimuth_right_rad = right_deg * M_PI / 180.0;
        t.frames.push_back(o);
    }
    return t;
}

TEST(Association, LocationSimilarityIsOneWhereExtentsOverlapAndFallsWithTheGap) {
    Observation a;
    a.azimuth_left_rad = 0.3;
    a.azimuth_right_rad = 0.2;
    Observation b = a;
    EXPECT_DOUBLE_EQ(zopp::associate::location_similarity(a, b, 0.1), 1.0);
    b.azimuth_left_rad = 0.15;
    b.azimuth_right_rad = 0.1;  // 0.05 rad apart
    EXPECT_NEAR(zopp::associate::location_similarity(a, b, 0.1), 0.5, 1e-12);
    // Wrap-around behind the car: 179 deg and -179 deg are 2 degrees apart.
    a.azimuth_left_rad = 179.0 * M_PI / 180.0;
    a.azimuth_right_rad = 179.0 * M_PI / 180.0;
    b.azimuth_left_rad = -179.0 * M_PI / 180.0;
    b.azimuth_right_rad = -179.0 * M_PI / 180.0;
    EXPECT_NEAR(zopp::associate::location_similarity(a, b, 4.0 * M_PI / 180.0), 0.5, 1e-9);
}

TEST(Association, OneObjectInTwoCamerasGetsOneIdAndANeighbourItsOwn) {
    // Camera 0 and 1 overlap around 25 degrees. Object A spans the seam (seen in both); object
    // B (same class, similar look) sits at 40 degrees in camera 1 only.
    std::vector<TrackObservations> tracks{
        track(0, 1, ClassId::kCar, unit(0), 0, 9, 27, 20),
        track(1, 4, ClassId::kCar, unit(0), 0, 9, 30, 22),
        track(1, 5, ClassId::kCar, unit(0, 0.3F), 0, 9, 45, 38),
    };
    for (const Method method : {Method::kPaper, Method::k3d}) {
        AssociationConfig config;
        config.method = method;
        const auto r = zopp::associate::associate_tracks(config, tracks);
        EXPECT_EQ(r.global_ids, (std::vector<std::uint32_t>{1, 1, 2}));
        EXPECT_EQ(r.num_objects, 2u);
    }
}

TEST(Association, AppearanceSeparatesObjectsAtTheSamePlace) {
    // Two different objects at the same azimuth in two cameras (one behind the other): the
    // looks decide (paper Fig. 3: v1 vs v5).
    std::vector<TrackObservations> tracks{
        track(0, 1, ClassId::kCar, unit(0), 0, 4, 30, 20),
        track(0, 2, ClassId::kPedestrian, unit(1), 0, 4, 30, 28),
        track(1, 1, ClassId::kPedestrian, unit(1), 0, 4, 29, 27),
        track(1, 2, ClassId::kCar, unit(0), 0, 4, 26, 18),
    };
    AssociationConfig config;
    config.method = Method::kPaper;
    const auto r = zopp::associate::associate_tracks(config, tracks);
    EXPECT_EQ(r.global_ids[0], r.global_ids[3]);
    EXPECT_EQ(r.global_ids[1], r.global_ids[2]);
    EXPECT_NE(r.global_ids[0], r.global_ids[1]);
}

TEST(Association, AnIdSwitchIsLinkedAcrossTimeButNotAcrossTheStreet) {
    std::vector<TrackObservations> tracks{
        track(0, 1, ClassId::kTruck, unit(2), 0, 9, 10, 5),
        track(0, 2, ClassId::kBus, unit(2), 11, 20, 11, 6),       // the same truck, relabelled
        track(0, 3, ClassId::kTruck, unit(2), 12, 20, -60, -65),  // another, far away
    };
    AssociationConfig config;
    config.method = Method::kPaper;
    const auto r = zopp::associate::associate_tracks(config, tracks);
    EXPECT_EQ(r.global_ids[0], r.global_ids[1]);
    EXPECT_NE(r.global_ids[0], r.global_ids[2]);
    EXPECT_EQ(r.temporal_links, 1u);
}

TEST(Association, TwoTracksOfOneCameraAtOneTimeAreNeverOneObject) {
    // Camera 1's two tracks both overlap camera 0's track; only one may join it.
    std::vector<TrackObservations> tracks{
        track(0, 1, ClassId::kCar, unit(0), 0, 5, 30, 20),
        track(1, 1, ClassId::kCar, unit(0), 0, 5, 30, 25),
        track(1, 2, ClassId::kCar, unit(0), 0, 5, 26, 21),
    };
    AssociationConfig config;
    config.method = Method::kPaper;
    const auto r = zopp::associate::associate_tracks(config, tracks);
    EXPECT_NE(r.global_ids[1], r.global_ids[2]);
    EXPECT_TRUE(r.global_ids[0] == r.global_ids[1] || r.global_ids[0] == r.global_ids[2]);
}

TEST(Association, SharedLidarPointsJoinWhatLooksDifferent) {
    // Appearance disagrees (another side of the object), but both masks hold the same points.
    std::vector<TrackObservations> tracks{
        track(0, 1, ClassId::kCar, unit(0), 0, 4, 27, 20),
        track(1, 1, ClassId::kCar, unit(3), 0, 4, 30, 24),
    };
    for (auto& t : tracks)
        for (auto& o : t.frames) {
            o.points = {10, 11, 12, 13, 14, 15};
            o.median_world = Eigen::Vector3d(10.0, 5.0, 1.0);
        }
    AssociationConfig config;
    config.method = Method::kPaper;
    EXPECT_NE(zopp::associate::associate_tracks(config, tracks).global_ids[0],
              zopp::associate::associate_tracks(config, tracks).global_ids[1]);
    config.method = Method::k3d;
    const auto r = zopp::associate::associate_tracks(config, tracks);
    EXPECT_EQ(r.global_ids[0], r.global_ids[1]);
}

TEST(Association, SameResultWithOneOrTwoThreads) {
    std::vector<TrackObservations> tracks;
    for (std::uint16_t k = 0; k < 40; ++k) {
        const double az = -150.0 + 7.3 * k;
        tracks.push_back(track(k % 5, static_cast<std::uint16_t>(k + 1), ClassId::kCar,
                               unit(k % 7, 0.1F * static_cast<float>(k % 3)), k % 9, 20 + k % 11,
                               az + 3, az));
    }
    std::vector<std::uint32_t> one;
    std::vector<std::uint32_t> two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = zopp::associate::associate_tracks({}, tracks).global_ids;
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = zopp::associate::associate_tracks({}, tracks).global_ids;
    }
    EXPECT_EQ(one, two);
}

}  // namespace
