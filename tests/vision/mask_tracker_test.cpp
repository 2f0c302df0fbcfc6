// SPDX-License-Identifier: MIT
// The mask tracker alone (no model): synthetic shapes with known ids on a grid, a stand-in
// prompter that segments like SAM (the object covering most of the box, its cells inside the
// box), and appearance from each object's own colour.
#include "zopp/vision/mask_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "zopp/vision/mask_render.hpp"

namespace {

using zopp::vision::BoxF;
using zopp::vision::Detection2D;
using zopp::vision::TrackMask;

constexpr int kM = 64;

float cx(int cell) {
    return static_cast<float>(cell) + 0.5F;
}  // a cell's centre

struct Shape {
    int id;      // truth id (> 0)
    float x, y;  // top-left, cells
    float w, h;
    int depth;  // smaller = in front
};

// A frame's truth: per cell the id of the front-most shape.
std::vector<int> truth_map(const std::vector<Shape>& shapes) {
    std::vector<int> ids(kM * kM, 0);
    std::vector<int> depth(kM * kM, 1 << 30);
    for (const Shape& s : shapes)
        for (int y = 0; y < kM; ++y)
            for (int x = 0; x < kM; ++x)
                if (cx(x) >= s.x && cx(x) < s.x + s.w && cx(y) >= s.y && cx(y) < s.y + s.h &&
                    s.depth < depth[static_cast<std::size_t>(y * kM + x)]) {
                    depth[static_cast<std::size_t>(y * kM + x)] = s.depth;
                    ids[static_cast<std::size_t>(y * kM + x)] = s.id;
                }
    return ids;
}

class TruthPrompter final : public zopp::vision::MaskPrompter {
  public:
    explicit TruthPrompter(std::vector<int> ids) : ids_(std::move(ids)) {}
    std::vector<std::vector<float>> decode(const std::vector<BoxF>& boxes,
                                           const std::vector<const std::vector<float>*>&) override {
        std::vector<std::vector<float>> out;
        for (const BoxF& b : boxes) {
            std::map<int, int> count;
            for_box(b, [&](std::size_t c) {
                if (ids_[c]) ++count[ids_[c]];
            });
            int best = 0;
            int most = 0;
            for (const auto& [id, n] : count)
                if (n > most) {
                    most = n;
                    best = id;
                }
            std::vector<float> logits(kM * kM, -1.0F);
            for_box(b, [&](std::size_t c) {
                if (best && ids_[c] == best) logits[c] = 1.0F;
            });
            out.push_back(std::move(logits));
        }
        return out;
    }
    std::vector<float> appearance(const std::vector<std::uint8_t>& mask) override {
        std::map<int, int> count;
        for (std::size_t c = 0; c < mask.size(); ++c)
            if (mask[c] && ids_[c]) ++count[ids_[c]];
        if (count.empty()) return {};
        const int id = std::max_element(count.begin(), count.end(), [](auto a, auto b) {
                           return a.second < b.second;
                       })->first;
        std::vector<float> look(8, 0.0F);
        look[static_cast<std::size_t>(id % 8)] = 1.0F;  // each object its own colour
        return look;
    }

  private:
    template <typename F>
    void for_box(const BoxF& b, const F& f) const {
        for (int y = std::max(0, static_cast<int>(b.y0));
             y < std::min(kM, static_cast<int>(std::ceil(b.y1))); ++y)
            for (int x = std::max(0, static_cast<int>(b.x0));
                 x < std::min(kM, static_cast<int>(std::ceil(b.x1))); ++x)
                if (cx(x) >= b.x0 && cx(x) < b.x1 && cx(y) >= b.y0 && cx(y) < b.y1)
                    f(static_cast<std::size_t>(y * kM + x));
    }
    std::vector<int> ids_;
};

// Detections from the truth: each visible shape's box, except those listed as missed.
std::vector<Detection2D> detect(const std::vector<Shape>& shapes,
                                const std::set<int>& missed = {}) {
    std::vector<Detection2D> out;
    for (const Shape& s : shapes)
        if (!missed.count(s.id)) out.push_back({{s.x, s.y, s.x + s.w, s.y + s.h}, 0.9F, 0});
    return out;
}

struct TrackRun {
    std::map<int, std::set<std::uint16_t>> ids_of_truth;  // truth id -> track ids seen on it
    std::map<int, int> frames_seen;                       // truth id -> frames with a track
    int id_switches = 0;
};

// Runs the tracker over frames of shapes; scores every track by its majority truth id.
TrackRun run_tracker(const std::vector<std::vector<Shape>>& frames,
                     const std::map<std::size_t, std::set<int>>& missed = {}) {
    zopp::vision::TrackerConfig config;
    config.detect_every = 3;
    const auto tracker = zopp::vision::make_mask_tracker(config, kM, kM * kM);
    TrackRun result;
    std::map<int, std::uint16_t> last;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const std::vector<int> ids = truth_map(frames[f]);
        TruthPrompter prompter(ids);
        const auto it = missed.find(f);
        const std::vector<Detection2D> dets =
            detect(frames[f], it == missed.end() ? std::set<int>{} : it->second);
        const std::vector<TrackMask> tracks =
            tracker->step(prompter, tracker->detects(f) ? &dets : nullptr);
        for (const TrackMask& t : tracks) {
            std::map<int, int> count;
            for (std::size_t c = 0; c < t.logits.size(); ++c)
                if (t.logits[c] > 0 && ids[c]) ++count[ids[c]];
            if (count.empty()) continue;
            const int truth = std::max_element(count.begin(), count.end(), [](auto a, auto b) {
                                  return a.second < b.second;
                              })->first;
            result.ids_of_truth[truth].insert(t.id);
            ++result.frames_seen[truth];
            if (last.count(truth) && last[truth] != t.id) ++result.id_switches;
            last[truth] = t.id;
        }
    }
    return result;
}

TEST(MaskTracker, ShapesThatNeverOverlapKeepTheirIds) {
    std::vector<std::vector<Shape>> frames;
    for (int f = 0; f < 20; ++f) {
        const auto t = static_cast<float>(f);
        frames.push_back(
            {{1, 2 + t, 5, 8, 6, 0}, {2, 50 - t, 20, 6, 10, 0}, {3, 10, 40 + t * 0.5F, 12, 5, 0}});
    }
    const TrackRun r = run_tracker(frames);
    EXPECT_EQ(r.id_switches, 0);
    for (int id = 1; id <= 3; ++id) {
        EXPECT_EQ(r.ids_of_truth.at(id).size(), 1u) << "shape " << id;
        EXPECT_EQ(r.frames_seen.at(id), 20) << "shape " << id;
    }
}

TEST(MaskTracker, ARepromptRecoversAMissedDetection) {
    // Shape 2 is missed by the detector at every detection frame after the first: the re-prompt
    // with its last box and mask carries it through all frames under one id.
    std::vector<std::vector<Shape>> frames;
    std::map<std::size_t, std::set<int>> missed;
    for (int f = 0; f < 12; ++f) {
        const auto t = static_cast<float>(f);
        frames.push_back({{1, 2 + t, 5, 8, 6, 0}, {2, 40, 30 - t, 8, 8, 0}});
        if (f > 0) missed[static_cast<std::size_t>(f)] = {2};
    }
    // Without the first frame's detection it would never exist; with it, it is never lost.
    const TrackRun r = run_tracker(frames, missed);
    EXPECT_EQ(r.ids_of_truth.at(2).size(), 1u);
    EXPECT_GE(r.frames_seen.at(2), 6);  // unconfirmed for 2 detection frames (0, 3) ends at 6
    EXPECT_EQ(r.id_switches, 0);
}

TEST(MaskTracker, AnOccludedShapeIsPickedUpAgainAndTheFrontOneKeepsItsId) {
    // Shape 2 passes behind shape 1 (fully hidden for 3 frames) and comes out the other side:
    // the front shape never changes id, the hidden one is tracked again once visible.
    std::vector<std::vector<Shape>> frames;
    for (int f = 0; f < 18; ++f) {
        const auto t = static_cast<float>(f);
        frames.push_back({{1, 24, 10, 10, 16, 0}, {2, 8 + 2 * t, 14, 6, 6, 1}});
    }
    const TrackRun r = run_tracker(frames);
    EXPECT_EQ(r.ids_of_truth.at(1).size(), 1u);
    EXPECT_EQ(r.frames_seen.at(1), 18);
    EXPECT_GE(r.frames_seen.at(2), 12);  // 18 frames, 3 hidden, at most 3 waiting for a detection
}

TEST(MaskTracker, CrossingShapesAreBothTrackedAfterwards) {
    std::vector<std::vector<Shape>> frames;
    for (int f = 0; f < 24; ++f) {
        const auto t = static_cast<float>(f);
        frames.push_back({{1, 4 + 2 * t, 20, 8, 8, 0}, {2, 52 - 2 * t, 22, 8, 8, 1}});
    }
    const TrackRun r = run_tracker(frames);
    EXPECT_GE(r.frames_seen.at(1), 20);
    EXPECT_GE(r.frames_seen.at(2), 16);
}

TEST(MaskRender, PixelsGoToTheLargestLogit) {
    std::vector<float> a(kM * kM, -1.0F);
    std::vector<float> b(kM * kM, -1.0F);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
            a[static_cast<std::size_t>(y * kM + x)] = 2.0F;
            if (x >= 5) b[static_cast<std::size_t>(y * kM + x)] = 3.0F;
        }
    const std::vector<TrackMask> tracks{{7, 0, a, {0, 0, 10, 10}}, {9, 0, b, {5, 0, 10, 10}}};
    zopp::core::Image16 out{kM * 2, kM * 2, {}};
    std::vector<float> best;
    zopp::vision::render_instances(tracks, kM, 0.5, out, best);
    EXPECT_EQ(out.pixels[static_cast<std::size_t>(4 * out.width_px + 4)], 7);    // cell (2, 2)
    EXPECT_EQ(out.pixels[static_cast<std::size_t>(4 * out.width_px + 16)], 9);   // cell (8, 2)
    EXPECT_EQ(out.pixels[static_cast<std::size_t>(40 * out.width_px + 40)], 0);  // outside
    const auto owner = zopp::vision::owner_map({&a, &b}, a.size());
    EXPECT_EQ(owner[2], 1);
    EXPECT_EQ(owner[7], 2);
}

// The plain per-pixel upsampling (each pixel's bilinear sample from its four cells, then the
// largest-logit rule): render_instances' row caching and vector lanes must give the same ids.
zopp::core::Image16 plain_render(
    const std::vector<TrackMask>& tracks, int m, double grid_per_px, int width, int height) {
    zopp::core::Image16 out{
        width, height, std::vector<std::uint16_t>(static_cast<std::size_t>(width * height), 0)};
    std::vector<float> best(out.pixels.size(), 0.0F);
    const auto sample = [&](double g, int& lo, int& hi) {
        g = std::clamp(g, 0.0, m - 1.0);
        lo = static_cast<int>(g);
        hi = std::min(lo + 1, m - 1);
        return static_cast<float>(g - lo);
    };
    for (const TrackMask& t : tracks) {
        const int x0 = std::max(0, static_cast<int>(std::floor((t.box.x0 - 1) / grid_per_px)));
        const int y0 = std::max(0, static_cast<int>(std::floor((t.box.y0 - 1) / grid_per_px)));
        const int x1 = std::min(width, static_cast<int>(std::ceil((t.box.x1 + 1) / grid_per_px)));
        const int y1 = std::min(height, static_cast<int>(std::ceil((t.box.y1 + 1) / grid_per_px)));
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                int rl = 0, rh = 0, cl = 0, ch = 0;
                const float rf = sample((y + 0.5) * grid_per_px - 0.5, rl, rh);
                const float cf = sample((x + 0.5) * grid_per_px - 0.5, cl, ch);
                const auto at = [&](int r, int c) {
                    return t.logits[static_cast<std::size_t>(r * m + c)];
                };
                const float upper = at(rl, cl) + cf * (at(rl, ch) - at(rl, cl));
                const float lower = at(rh, cl) + cf * (at(rh, ch) - at(rh, cl));
                const float v = upper + rf * (lower - upper);
                const auto p = static_cast<std::size_t>(y * width + x);
                if (v > (out.pixels[p] ? best[p] : 0.0F)) {
                    best[p] = v;
                    out.pixels[p] = t.id;
                }
            }
    }
    return out;
}

// Overlapping tracks of smooth random logits, boxes of odd widths (vector tails), a shrink and
// an enlargement of the grid.
std::vector<TrackMask> random_tracks(int m, std::uint32_t seed) {
    std::vector<TrackMask> tracks;
    for (int k = 0; k < 6; ++k) {
        std::vector<float> logits(static_cast<std::size_t>(m * m));
        const float fx = 0.3F + 0.1F * static_cast<float>(k);
        for (int y = 0; y < m; ++y)
            for (int x = 0; x < m; ++x) {
                seed = seed * 1664525U + 1013904223U;
                logits[static_cast<std::size_t>(y * m + x)] =
                    std::sin(fx * static_cast<float>(x)) + std::cos(0.2F * static_cast<float>(y)) +
                    static_cast<float>(seed >> 24) / 512.0F - 0.6F;
            }
        const float x0 = static_cast<float>((7 * k) % (m / 2));
        const float y0 = static_cast<float>((5 * k) % (m / 2));
        tracks.push_back(
            {static_cast<std::uint16_t>(k + 1),
             0,
             logits,
             {x0, y0, x0 + static_cast<float>(m / 3 + k), y0 + static_cast<float>(m / 4 + k)}});
    }
    return tracks;
}

TEST(MaskRender, FastPathGivesThePlainIds) {
    for (const double grid_per_px : {256.0 / 1920.0, 0.5, 1.7}) {
        const int m = 48;
        const std::vector<TrackMask> tracks = random_tracks(m, 99);
        const auto width = static_cast<int>(std::lround(m / grid_per_px)) + 3;
        const auto height = static_cast<int>(std::lround(m / grid_per_px * 0.7));
        const zopp::core::Image16 expected = plain_render(tracks, m, grid_per_px, width, height);
        // A dirty image and scratch: every pixel must be written, and stale logits not read.
        zopp::core::Image16 out{width, height,
                                std::vector<std::uint16_t>(expected.pixels.size(), 77)};
        std::vector<float> best(expected.pixels.size() * 3, 1e9F);
        zopp::vision::render_instances(tracks, m, grid_per_px, out, best);
        ASSERT_EQ(out.pixels, expected.pixels) << grid_per_px;
        std::size_t owned = 0;
        for (const std::uint16_t id : out.pixels)
            owned += id != 0;
        EXPECT_GT(owned, expected.pixels.size() / 20);  // the case is not empty
    }
}

TEST(MaskRender, OwnerMapIsThePlainLargestLogit) {
    const int m = 37;  // cells not a multiple of 4 (the vector tail)
    const std::vector<TrackMask> tracks = random_tracks(m, 7);
    std::vector<const std::vector<float>*> masks;
    for (const TrackMask& t : tracks)
        masks.push_back(&t.logits);
    const auto cells = static_cast<std::size_t>(m * m);
    const std::vector<std::uint16_t> owner = zopp::vision::owner_map(masks, cells);
    std::size_t owned = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        std::uint16_t who = 0;
        float best = 0.0F;
        for (std::size_t k = 0; k < masks.size(); ++k)
            if ((*masks[k])[c] > best) {
                best = (*masks[k])[c];
                who = static_cast<std::uint16_t>(k + 1);
            }
        ASSERT_EQ(owner[c], who) << c;
        owned += who != 0;
    }
    EXPECT_GT(owned, cells / 4);
    EXPECT_LT(owned, cells);
}

TEST(MaskRender, PooledFeatureIsTheMaskedMean) {
    // Two channels: channel 0 is 1 in the left half, channel 1 is 1 in the right half.
    std::vector<float> embedding(2 * 4 * 4, 0.0F);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            embedding[static_cast<std::size_t>((x < 2 ? 0 : 16) + y * 4 + x)] = 1.0F;
    std::vector<std::uint8_t> left(8 * 8, 0);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 4; ++x)
            left[static_cast<std::size_t>(y * 8 + x)] = 1;
    const auto f = zopp::vision::pooled_feature(embedding, 2, 4, 4, left, 8);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_FLOAT_EQ(f[0], 1.0F);
    EXPECT_FLOAT_EQ(f[1], 0.0F);
    EXPECT_TRUE(
        zopp::vision::pooled_feature(embedding, 2, 4, 4, std::vector<std::uint8_t>(64, 0), 8)
            .empty());
    // One cell in the last column and one past an empty 8-cell word: both counted (the scan
    // skips empty words).
    std::vector<std::uint8_t> sparse(12 * 12, 0);
    sparse[11] = 1;          // row 0, column 11: channel 1
    sparse[5 * 12 + 9] = 1;  // row 5, column 9: channel 1
    sparse[7 * 12 + 0] = 1;  // row 7, column 0: channel 0
    const auto g = zopp::vision::pooled_feature(embedding, 2, 4, 4, sparse, 12);
    ASSERT_EQ(g.size(), 2u);
    EXPECT_FLOAT_EQ(g[0], static_cast<float>(1 / std::sqrt(5.0)));
    EXPECT_FLOAT_EQ(g[1], static_cast<float>(2 / std::sqrt(5.0)));
}

}  // namespace
