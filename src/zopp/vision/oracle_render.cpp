// SPDX-License-Identifier: MIT
// Step 3 of the oracle: one frame's masks.
#include "zopp/vision/oracle_impl.hpp"
#include "zopp/vision/random.hpp"

namespace zopp::vision {
namespace {

using namespace oracle_detail;

// The class a pixel of gt class pixel_class shows when its object (gt class object_class) is
// tracked as track_class: the confusion carries over to the object's parts (a bicyclist taken
// for a motorcyclist has a motorcycle under it).
ClassId pixel_class(ClassId pixel_class, ClassId object_class, ClassId track_class) {
    if (object_class == track_class) return pixel_class;
    if (pixel_class == object_class) return track_class;
    if (similar_class_group(pixel_class) == 2 && similar_class_group(track_class) == 3) {
        return track_class == ClassId::kMotorcyclist ? ClassId::kMotorcycle : ClassId::kBicycle;
    }
    return pixel_class;
}

}  // namespace

// One frame's rendering context: the truth, the frame's assignment and its noise draws.
struct CameraOracle::Impl::FrameRender {
    const Impl& m;
    std::size_t f;
    const core::Image16& gt;
    const core::Image8* gt_sem;
    const FrameAssignment& assign;

    std::uint16_t label(std::size_t p) const { return lookup(assign, gt.pixels[p]); }
    ClassId sem_at(std::size_t p) const {
        return gt_sem ? static_cast<ClassId>(
                            gt_sem->pixels[p * static_cast<std::size_t>(gt_sem->channels)])
                      : ClassId::kUnlabeled;
    }
    // The semantic class the output shows for source pixel q.
    ClassId semantic_of(std::size_t q, std::uint16_t track) const {
        const ClassId s = sem_at(q);
        if (track != 0) {
            const TrackInfo& info = m.tracks[track];
            if (gt.pixels[q] == info.object)
                return pixel_class(s, info.object_class, info.class_id);
            return info.class_id;
        }
        if (gt.pixels[q] != 0) return ClassId::kUnlabeled;  // a missed thing: nothing found
        return m.prompt_of[static_cast<std::size_t>(s)] >= 0 ? s : ClassId::kUnlabeled;
    }
    // Grow (1) / shrink (2) / neither (0) per track in this frame.
    int growth(std::uint16_t track) const {
        if (track == 0) return 0;
        const double u = uniform01(hash_key({m.seed, m.cam, f, track, kGrow}));
        if (u < m.config.noise.dilate) return 1;
        if (u < m.config.noise.dilate + m.config.noise.erode) return 2;
        return 0;
    }
    // The pixel whose label pixel (x, y) = p shows: itself, or on a boundary (the first
    // differing 4-neighbour q, in a per-pixel random order) q where the neighbour's mask bleeds
    // into the background, the mask shrinks, or the boundary pixel flips.
    std::size_t source(int x, int y, std::size_t p) const {
        const auto w = static_cast<std::size_t>(m.width);
        const std::uint16_t a = label(p);
        const ClassId sa = sem_at(p);
        const std::uint64_t h = hash_key({m.seed, m.cam, f, p, kNeighbour});
        bool boundary = false;
        std::size_t q = p;
        for (int k = 0; k < 4 && !boundary; ++k) {
            const int dir = static_cast<int>((h + static_cast<std::uint64_t>(k)) % 4);
            const int nx = x + (dir == 0 ? 1 : dir == 1 ? -1 : 0);
            const int ny = y + (dir == 2 ? 1 : dir == 3 ? -1 : 0);
            if (nx < 0 || ny < 0 || nx >= m.width || ny >= m.height) continue;
            q = static_cast<std::size_t>(ny) * w + static_cast<std::size_t>(nx);
            boundary = label(q) != a || sem_at(q) != sa;
        }
        if (!boundary) return p;
        const std::uint16_t b = label(q);
        if (a == 0 && b != 0 && growth(b) == 1) return q;  // the neighbour's mask bleeds out
        if (a != 0 && b == 0 && growth(a) == 2) return q;  // the mask shrinks
        if (uniform01(hash_key({m.seed, m.cam, f, p, kFlip})) < m.config.noise.boundary_flip)
            return q;
        return p;
    }
};

// 3. One frame's masks (each pixel's noise is a hash of its coordinates).
void CameraOracle::Impl::render(std::size_t f,
                                const core::Image16& gt,
                                const core::Image8* gt_sem,
                                core::Image16& out,
                                core::Image8* out_sem) const {
    const std::size_t w = static_cast<std::size_t>(width);
    const std::size_t num_pixels = w * static_cast<std::size_t>(height);
    out.width_px = width;
    out.height_px = height;
    out.pixels.assign(num_pixels, 0);
    if (gt_sem) {
        out_sem->width_px = width;
        out_sem->height_px = height;
        out_sem->channels = 1;
        out_sem->pixels.assign(num_pixels, 0);
    }
    const FrameRender frame{*this, f, gt, gt_sem, assignment[f]};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
            const std::size_t source = frame.source(x, y, p);
            const std::uint16_t track = frame.label(source);
            out.pixels[p] = track;
            if (out_sem)
                out_sem->pixels[p] = static_cast<std::uint8_t>(frame.semantic_of(source, track));
        }
    }
}

}  // namespace zopp::vision
