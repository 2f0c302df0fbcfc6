// SPDX-License-Identifier: MIT
// The torch backend's pure parts: letterbox, detection selection, prompt synonyms.
#include <algorithm>
#include <cstring>

#include <gtest/gtest.h>

#include "zopp/vision/detections.hpp"
#include "zopp/vision/letterbox.hpp"
#include "zopp/vision/prompt_synonyms.hpp"

namespace {

using zopp::core::ClassId;

TEST(Letterbox, LongerSideToSizeTopLeft) {
    const auto box = zopp::vision::make_letterbox(1600, 900, 1024);
    EXPECT_DOUBLE_EQ(box.scale, 0.64);
    EXPECT_EQ(box.width_px, 1024);
    EXPECT_EQ(box.height_px, 576);
}

TEST(Letterbox, ConstantImageStaysConstantAndPaddingIsZero) {
    zopp::core::Image8 image{160, 100, 3, {}};
    for (int i = 0; i < 160 * 100; ++i)
        image.pixels.insert(image.pixels.end(), {255, 51, 0});
    const auto t = zopp::vision::make_image_transform(160, 100, 64);
    std::vector<float> out(3 * 64 * 64);
    std::vector<float> scratch;
    zopp::vision::fill_input(image, t, out, scratch);
    EXPECT_EQ(t.box.height_px, 40);
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; ++x) {
            const auto p = static_cast<std::size_t>(y * 64 + x);
            const bool inside = y < 40;
            EXPECT_NEAR(out[p], inside ? 1.0F : 0.0F, 1e-5F);
            EXPECT_NEAR(out[4096 + p], inside ? 0.2F : 0.0F, 1e-5F);
            EXPECT_NEAR(out[8192 + p], 0.0F, 1e-6F);
        }
    }
}

TEST(Letterbox, ShrinkingAveragesInsteadOfAliasing) {
    // A one-pixel checkerboard shrunk 4x is grey everywhere (a point sampler would keep it).
    zopp::core::Image8 image{64, 64, 1, std::vector<std::uint8_t>(64 * 64)};
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            image.pixels[static_cast<std::size_t>(y * 64 + x)] = ((x + y) % 2) ? 255 : 0;
    const auto t = zopp::vision::make_image_transform(64, 64, 16);
    std::vector<float> out(3 * 16 * 16);
    std::vector<float> scratch;
    zopp::vision::fill_input(image, t, out, scratch);
    for (int p = 0; p < 256; ++p)
        EXPECT_NEAR(out[static_cast<std::size_t>(p)], 0.5F, 0.05F);
}

// The straightforward two-pass letterbox (a whole-image vertical pass, then the horizontal
// one, each output a loop over its count taps, then / 255 and the clamp): fill_input must give
// the same bits, whatever its loop order, ring buffer and vector lanes.
std::vector<float> reference_input(const zopp::core::Image8& rgb,
                                   const zopp::vision::ImageTransform& t) {
    const auto s = static_cast<std::size_t>(t.box.size);
    const auto w = static_cast<std::size_t>(t.box.width_px);
    const auto h = static_cast<std::size_t>(t.box.height_px);
    const auto ch = static_cast<std::size_t>(rgb.channels);
    const auto in_w = static_cast<std::size_t>(rgb.width_px);
    std::vector<float> mid(h * in_w * 3);
    for (std::size_t o = 0; o < h; ++o)
        for (std::size_t x = 0; x < in_w; ++x)
            for (std::size_t c = 0; c < 3; ++c) {
                float acc = 0.0F;
                for (int k = 0; k < t.y.count[o]; ++k) {
                    const auto src = static_cast<std::size_t>(t.y.first[o] + k);
                    acc += t.y.weights[o * static_cast<std::size_t>(t.y.max_taps) +
                                       static_cast<std::size_t>(k)] *
                           rgb.pixels[(src * in_w + x) * ch + (ch == 1 ? 0 : c)];
                }
                mid[(o * in_w + x) * 3 + c] = acc;
            }
    std::vector<float> out(3 * s * s, 0.0F);
    for (std::size_t o = 0; o < h; ++o)
        for (std::size_t x = 0; x < w; ++x)
            for (std::size_t c = 0; c < 3; ++c) {
                float acc = 0.0F;
                for (int k = 0; k < t.x.count[x]; ++k) {
                    const auto src = static_cast<std::size_t>(t.x.first[x] + k);
                    acc += t.x.weights[x * static_cast<std::size_t>(t.x.max_taps) +
                                       static_cast<std::size_t>(k)] *
                           mid[(o * in_w + src) * 3 + c];
                }
                out[c * s * s + o * s + x] = std::clamp(acc / 255.0F, 0.0F, 1.0F);
            }
    return out;
}

TEST(Letterbox, FastPathGivesTheReferenceBits) {
    struct Case {
        int width, height, channels, size;
    };
    // Shrinks (1920 -> 1024 as SAM's input, odd factors), an enlargement, grey, a tall image;
    // their tap counts (non-zero weights only) are 4, 4, 2, 6 and 5 (fill_input's unrolled
    // cases), and the last one's 9 (its general loop).
    for (const Case c : {Case{192, 128, 3, 102}, Case{97, 61, 3, 64}, Case{40, 30, 3, 64},
                         Case{83, 50, 1, 32}, Case{45, 90, 3, 37}, Case{200, 120, 3, 40}}) {
        zopp::core::Image8 image{c.width, c.height, c.channels, {}};
        image.pixels.resize(static_cast<std::size_t>(c.width * c.height * c.channels));
        std::uint32_t state = 12345;
        for (std::uint8_t& v : image.pixels) {
            state = state * 1664525U + 1013904223U;
            v = static_cast<std::uint8_t>(state >> 24);
        }
        const auto t = zopp::vision::make_image_transform(c.width, c.height, c.size);
        for (const zopp::vision::ResampleAxis* axis : {&t.x, &t.y})  // zero taps are dropped
            for (std::size_t o = 0; o < axis->first.size(); ++o)
                for (int k = 0; k < axis->count[o]; ++k)
                    ASSERT_GT(axis->weights[o * static_cast<std::size_t>(axis->max_taps) +
                                            static_cast<std::size_t>(k)],
                              0.0F);
        const std::vector<float> expected = reference_input(image, t);
        // Both kernels where the CPU has AVX2 (the baseline SSE2 one alone elsewhere).
        for (const bool avx2 : {true, false}) {
            if (zopp::vision::set_letterbox_avx2(avx2) != avx2) continue;
            // A dirty output and scratch: every value must be written, padding included.
            std::vector<float> out(expected.size(), 7.0F);
            std::vector<float> scratch(5, -3.0F);
            zopp::vision::fill_input(image, t, out, scratch);
            ASSERT_EQ(std::memcmp(out.data(), expected.data(), out.size() * sizeof(float)), 0)
                << c.width << "x" << c.height << "x" << c.channels << " -> " << c.size
                << (avx2 ? " (AVX2)" : " (SSE2)");
        }
        zopp::vision::set_letterbox_avx2(true);
    }
}

TEST(Detections, ThresholdsSizeAndPerPromptNms) {
    // Input frame at scale 0.5 of a 200 x 100 camera.
    const std::vector<float> boxes{10, 10, 20,  20,   // 0: kept
                                   11, 10, 21,  20,   // 1: same prompt, IoU 0.82 with 0: suppressed
                                   11, 10, 21,  20,   // 2: other prompt: kept
                                   30, 30, 40,  40,   // 3: below box threshold
                                   0,  0,  100, 50,   // 4: the whole image: dropped (size)
                                   50, 10, 60,  20,   // 5: label score below text threshold
                                   60, 10, 70,  20};  // 6: padding (label -1)
    const std::vector<float> scores{0.9F, 0.8F, 0.7F, 0.2F, 0.95F, 0.9F, 0.99F};
    const std::vector<float> label_scores{0.9F, 0.8F, 0.7F, 0.2F, 0.95F, 0.1F, 0.99F};
    const std::vector<std::int64_t> labels{0, 0, 1, 0, 0, 0, -1};
    const auto kept =
        zopp::vision::select_detections(boxes, scores, label_scores, labels, 0.5, 200, 100, {});
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].prompt, 0);
    EXPECT_FLOAT_EQ(kept[0].box.x0, 20.0F);  // camera pixels
    EXPECT_FLOAT_EQ(kept[0].box.x1, 40.0F);
    EXPECT_EQ(kept[1].prompt, 1);
}

TEST(PromptSynonyms, DatasetNamesAndEverydayPhrases) {
    const std::vector<std::pair<std::string, ClassId>> cases{
        {"traffic cone", ClassId::kConstructionCone},
        {"traffic_cone", ClassId::kConstructionCone},
        {"construction_vehicle", ClassId::kOtherVehicle},
        {"person", ClassId::kPedestrian},
        {"a pedestrian", ClassId::kPedestrian},
        {"Pedestrians", ClassId::kPedestrian},
        {"the cars", ClassId::kCar},
        {"buses", ClassId::kBus},
        {"human.pedestrian.adult", ClassId::kPedestrian},
        {"vehicle.bus.rigid", ClassId::kBus},
        {"movable_object.trafficcone", ClassId::kConstructionCone},
        {"the red car", ClassId::kCar},
        {"traffic lights", ClassId::kTrafficLight},
        {"Cyclist", ClassId::kBicyclist},
    };
    for (const auto& [text, id] : cases) {
        const auto found = zopp::vision::class_of_phrase(text);
        ASSERT_TRUE(found.has_value()) << text;
        EXPECT_EQ(*found, id) << text;
    }
    for (const std::string text : {"bus stop", "dragon", "a", ""})
        EXPECT_FALSE(zopp::vision::class_of_phrase(text).has_value()) << text;
}

}  // namespace
