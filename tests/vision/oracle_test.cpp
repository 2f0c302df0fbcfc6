// SPDX-License-Identifier: MIT
// The oracle backend: ideal reproduces the truth exactly; samtrack is noisy in the documented
// ways; results do not depend on the thread count.
#include "zopp/vision/oracle.hpp"

#include <map>
#include <set>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

namespace {

using zopp::core::ClassId;
using zopp::core::Image16;
using zopp::core::Image8;

// Frames of a 100 x 60 camera: object 7 (a car, a 20 x 30 px block) moving right, object 9 (a
// truck, 40 x 40 px) fixed, object 12 (a pedestrian 4 px tall, small) fixed; road elsewhere.
struct Truth {
    std::vector<Image16> instance;
    std::vector<Image8> semantic;
    std::vector<std::pair<std::uint32_t, ClassId>> classes{
        {7, ClassId::kCar}, {9, ClassId::kTruck}, {12, ClassId::kPedestrian}};
};

Truth make_truth(std::size_t frames) {
    Truth t;
    for (std::size_t f = 0; f < frames; ++f) {
        Image16 ids{100, 60, std::vector<std::uint16_t>(6000, 0)};
        Image8 sem{100, 60, 1,
                   std::vector<std::uint8_t>(6000, static_cast<std::uint8_t>(ClassId::kRoad))};
        auto fill = [&](int x0, int y0, int w, int h, std::uint16_t id, ClassId c) {
            for (int y = y0; y < y0 + h; ++y)
                for (int x = x0; x < x0 + w; ++x) {
                    ids.pixels[static_cast<std::size_t>(y * 100 + x)] = id;
                    sem.pixels[static_cast<std::size_t>(y * 100 + x)] =
                        static_cast<std::uint8_t>(c);
                }
        };
        fill(55, 10, 40, 40, 9, ClassId::kTruck);
        fill(2 + static_cast<int>(f), 20, 30, 20, 7, ClassId::kCar);
        fill(40, 50, 2, 4, 12, ClassId::kPedestrian);
        t.instance.push_back(ids);
        t.semantic.push_back(sem);
    }
    return t;
}

zopp::vision::CameraOracleResult emulate(const Truth& t,
                                         const std::string& profile,
                                         std::uint64_t seed = 1) {
    zopp::vision::OracleConfig config;
    config.noise = *zopp::vision::builtin_profile(profile);
    config.seed = seed;
    return zopp::vision::emulate_camera(config, 0, {t.instance, t.semantic, t.classes});
}

TEST(Oracle, IdealReproducesTheTruthWithOneTrackPerObject) {
    const Truth t = make_truth(12);
    const auto r = emulate(t, "ideal");
    ASSERT_EQ(r.tracks.size(), 3u);
    std::map<std::uint16_t, std::uint16_t> gt_of;  // track -> gt id
    for (std::size_t f = 0; f < 12; ++f) {
        for (std::size_t p = 0; p < 6000; ++p) {
            const std::uint16_t g = t.instance[f].pixels[p];
            const std::uint16_t k = r.instance[f].pixels[p];
            ASSERT_EQ(g == 0, k == 0);
            if (g != 0) {
                auto [it, inserted] = gt_of.try_emplace(k, g);
                ASSERT_EQ(it->second, g);
            }
            ASSERT_EQ(r.semantic[f].pixels[p], t.semantic[f].pixels[p]);
        }
    }
    for (const auto& track : r.tracks) {
        EXPECT_EQ(track.global_id, 0u);
        EXPECT_EQ(track.embedding.size(), 32u);
        const ClassId truth = gt_of[track.id] == 7   ? ClassId::kCar
                              : gt_of[track.id] == 9 ? ClassId::kTruck
                                                     : ClassId::kPedestrian;
        EXPECT_EQ(track.class_id, truth);
    }
    EXPECT_EQ(r.id_switches, 0u);
}

TEST(Oracle, SamtrackMissesSmallObjectsAndBlursBoundaries) {
    const Truth t = make_truth(20);
    std::size_t small_found = 0;
    std::size_t boundary_errors = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const auto r = emulate(t, "samtrack", seed);
        for (std::size_t f = 0; f < 20; ++f) {
            // The 4 px pedestrian (4/60 of the image height, between min and full height).
            const std::uint16_t k = r.instance[f].pixels[52 * 100 + 40];
            if (k != 0) ++small_found;
            for (std::size_t p = 0; p < 6000; ++p)
                if ((t.instance[f].pixels[p] == 0) != (r.instance[f].pixels[p] == 0))
                    ++boundary_errors;
        }
    }
    EXPECT_LT(small_found, 200u * 7 / 10);  // found in under 70% of its frames
    EXPECT_GT(boundary_errors, 0u);
}

TEST(Oracle, TracksCarryPromptsAndOnlyPromptedClassesAppear) {
    const Truth t = make_truth(5);
    zopp::vision::OracleConfig config;
    config.noise = *zopp::vision::builtin_profile("ideal");
    config.prompts = {{"the big truck", ClassId::kTruck}};  // the interactive mode: one prompt
    const auto r = zopp::vision::emulate_camera(config, 0, {t.instance, t.semantic, t.classes});
    ASSERT_EQ(r.tracks.size(), 1u);
    EXPECT_EQ(r.tracks[0].class_id, ClassId::kTruck);
    EXPECT_EQ(r.tracks[0].prompt, "the big truck");
    EXPECT_EQ(r.instance[0].pixels[30 * 100 + 10], 0);  // the car is not segmented
    EXPECT_EQ(r.semantic[0].pixels[0], 0);              // nor the road (no prompt)
}

TEST(Oracle, SameResultWithOneOrTwoThreads) {
    const Truth t = make_truth(15);
    zopp::vision::CameraOracleResult one;
    zopp::vision::CameraOracleResult two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = emulate(t, "harsh", 3);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = emulate(t, "harsh", 3);
    }
    ASSERT_EQ(one.tracks.size(), two.tracks.size());
    for (std::size_t f = 0; f < 15; ++f) {
        EXPECT_EQ(one.instance[f].pixels, two.instance[f].pixels);
        EXPECT_EQ(one.semantic[f].pixels, two.semantic[f].pixels);
    }
    for (std::size_t i = 0; i < one.tracks.size(); ++i)
        EXPECT_EQ(one.tracks[i].embedding, two.tracks[i].embedding);
}

TEST(Oracle, ConfusesOnlySimilarClasses) {
    const Truth t = make_truth(3);
    std::set<ClassId> truck_labels;
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
        zopp::vision::OracleConfig config;
        config.noise = *zopp::vision::builtin_profile("ideal");
        config.noise.class_confusion = 0.5;
        config.seed = seed;
        const auto r = zopp::vision::emulate_camera(config, 0, {t.instance, t.semantic, t.classes});
        for (const auto& track : r.tracks) {
            if (track.class_id == ClassId::kCar || track.class_id == ClassId::kPedestrian) continue;
            truck_labels.insert(track.class_id);
        }
    }
    EXPECT_EQ(truck_labels,
              (std::set<ClassId>{ClassId::kTruck, ClassId::kBus, ClassId::kOtherVehicle}));
}

}  // namespace
