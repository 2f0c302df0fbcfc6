// SPDX-License-Identifier: MIT
#include "zopp/vision/mask_tracker.hpp"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "zopp/core/assignment.hpp"

namespace zopp::vision {
namespace {

struct Track {
    std::uint16_t id = 0;  ///< 0 until it first owns pixels
    int prompt = -1;
    float score = 0;
    std::vector<float> logits;  ///< the last frame's mask
    bool visible = false;       ///< owned pixels in the last frame
    BoxF box;
    BoxF previous_box;
    bool has_previous = false;
    int lost = 0;
    int unconfirmed = 0;
    std::vector<double> embedding_sum;
    std::vector<float> embedding;
    int frames = 0;
};

// A mask's cells (1 = logit > 0) with its bounding box (cells [x0, x1) x [y0, y1)) and count:
// the pairwise IoUs and the new-object test below only visit the boxes' overlap, so their
// cost follows the objects' area rather than the grid's (issue 18's per-image budget).
struct BinaryMask {
    std::vector<std::uint8_t> cells;
    int x0 = 0;
    int y0 = 0;
    int x1 = 0;  ///< x0 == x1: empty
    int y1 = 0;
    std::size_t count = 0;
};

BinaryMask binary(const std::vector<float>& logits, int m) {
    BinaryMask mask{std::vector<std::uint8_t>(logits.size()), m, m, 0, 0, 0};
    for (int y = 0; y < m; ++y) {
        const float* row =
            logits.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(m);
        std::uint8_t* out =
            mask.cells.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(m);
        std::size_t in_row = 0;
        for (int x = 0; x < m; ++x) {
            out[x] = row[x] > 0.0F ? 1 : 0;
            in_row += out[x];
        }
        if (!in_row) continue;
        mask.count += in_row;
        mask.y0 = std::min(mask.y0, y);
        mask.y1 = y + 1;
        int first = 0;
        while (!out[first])
            ++first;
        int last = m - 1;
        while (!out[last])
            --last;
        mask.x0 = std::min(mask.x0, first);
        mask.x1 = std::max(mask.x1, last + 1);
    }
    if (!mask.count) mask.x0 = mask.y0 = mask.x1 = mask.y1 = 0;
    return mask;
}

// Cells of a & b (b_weight = 1) or of a & ~b (b_weight = 0) inside a's box.
std::size_t overlap_count(const BinaryMask& a,
                          const std::vector<std::uint8_t>& b,
                          int m,
                          bool inside_b) {
    std::size_t n = 0;
    const auto flip = static_cast<std::uint8_t>(inside_b ? 0 : 1);
    for (int y = a.y0; y < a.y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(m);
        for (int x = a.x0; x < a.x1; ++x)
            n += static_cast<std::size_t>(a.cells[row + static_cast<std::size_t>(x)] &
                                          (b[row + static_cast<std::size_t>(x)] ^ flip));
    }
    return n;
}

double mask_iou(const BinaryMask& a, const BinaryMask& b, int m) {
    const int x0 = std::max(a.x0, b.x0);
    const int y0 = std::max(a.y0, b.y0);
    const int x1 = std::min(a.x1, b.x1);
    const int y1 = std::min(a.y1, b.y1);
    std::size_t inter = 0;
    for (int y = y0; y < y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(m);
        for (int x = x0; x < x1; ++x)
            inter += static_cast<std::size_t>(a.cells[row + static_cast<std::size_t>(x)] &
                                              b.cells[row + static_cast<std::size_t>(x)]);
    }
    const std::size_t uni = a.count + b.count - inter;
    return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

void add_cells(const BinaryMask& a, std::vector<std::uint8_t>& into, int m) {
    for (int y = a.y0; y < a.y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(m);
        for (int x = a.x0; x < a.x1; ++x)
            into[row + static_cast<std::size_t>(x)] |= a.cells[row + static_cast<std::size_t>(x)];
    }
}

double cosine(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.empty() || b.empty() || a.size() != b.size()) return 0.5;  // unknown: neutral
    double dot = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        dot += static_cast<double>(a[i]) * b[i];
    return std::max(0.0, dot);
}

// Every owner's cells: bounding box and count, in one pass over the owner map (index = owner).
struct Owned {
    int x0, y0, x1, y1;
    std::size_t count;
};
std::vector<Owned> owned_boxes(const std::vector<std::uint16_t>& owner, std::size_t owners, int m) {
    std::vector<Owned> out(owners + 1, Owned{m, m, -1, -1, 0});
    for (int y = 0; y < m; ++y) {
        const std::uint16_t* row =
            owner.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(m);
        for (int x = 0; x < m; ++x) {
            Owned& o = out[row[x]];
            ++o.count;
            o.x0 = std::min(o.x0, x);
            o.y0 = std::min(o.y0, y);
            o.x1 = std::max(o.x1, x);
            o.y1 = std::max(o.y1, y);
        }
    }
    return out;
}

class RedetectTracker final : public MaskTracker {
  public:
    RedetectTracker(const TrackerConfig& config, int mask_size, double image_area_cells)
        : config_(config),
          m_(mask_size),
          min_cells_(std::max(1.0, config.min_area_fraction * image_area_cells)) {}

    [[nodiscard]] bool detects(std::size_t frame) const override {
        return config_.detect_every <= 1 ||
               frame % static_cast<std::size_t>(config_.detect_every) == 0;
    }

    std::vector<TrackMask> step(MaskPrompter& prompter,
                                const std::vector<Detection2D>* detections) override {
        propagate(prompter);
        if (detections) match_detections(prompter, *detections);
        return settle(prompter, detections != nullptr);
    }

    [[nodiscard]] std::vector<TrackRecord> records() const override {
        std::vector<TrackRecord> all = ended_;
        for (const Track& t : live_)
            if (t.frames > 0) all.push_back(record(t));
        std::sort(all.begin(), all.end(),
                  [](const TrackRecord& a, const TrackRecord& b) { return a.id < b.id; });
        return all;
    }

  private:
    // The box a live track re-prompts with: moved by its last motion, grown by the margin.
    [[nodiscard]] BoxF predicted_box(const Track& t) const {
        BoxF b = t.box;
        if (t.has_previous && t.visible) {
            const float dx = (b.x0 + b.x1 - t.previous_box.x0 - t.previous_box.x1) / 2;
            const float dy = (b.y0 + b.y1 - t.previous_box.y0 - t.previous_box.y1) / 2;
            b = {b.x0 + dx, b.y0 + dy, b.x1 + dx, b.y1 + dy};
        }
        const auto mx = static_cast<float>(config_.box_margin) * (b.x1 - b.x0);
        const auto my = static_cast<float>(config_.box_margin) * (b.y1 - b.y0);
        const auto m = static_cast<float>(m_);
        return {std::clamp(b.x0 - mx, 0.0F, m), std::clamp(b.y0 - my, 0.0F, m),
                std::clamp(b.x1 + mx, 0.0F, m), std::clamp(b.y1 + my, 0.0F, m)};
    }

    void propagate(MaskPrompter& prompter) {
        if (live_.empty()) return;
        std::vector<BoxF> boxes;
        std::vector<const std::vector<float>*> previous;
        for (const Track& t : live_) {
            boxes.push_back(predicted_box(t));
            previous.push_back(t.visible ? &t.logits : nullptr);
        }
        std::vector<std::vector<float>> masks = prompter.decode(boxes, previous);
        for (std::size_t i = 0; i < live_.size(); ++i)
            live_[i].logits = std::move(masks[i]);
    }

    void match_detections(MaskPrompter& prompter, const std::vector<Detection2D>& detections) {
        for (Track& t : live_)
            ++t.unconfirmed;
        if (detections.empty()) return;
        std::vector<BoxF> boxes;
        for (const Detection2D& d : detections)
            boxes.push_back(d.box);
        std::vector<std::vector<float>> masks =
            prompter.decode(boxes, std::vector<const std::vector<float>*>(boxes.size(), nullptr));
        std::vector<BinaryMask> det_bin;
        std::vector<std::vector<float>> det_look;
        for (const std::vector<float>& m : masks) {
            det_bin.push_back(binary(m, m_));
            det_look.push_back(prompter.appearance(det_bin.back().cells));
        }
        const std::size_t rows = live_.size();
        const std::size_t cols = detections.size();
        std::vector<double> weights(rows * cols, 0.0);
        std::vector<std::uint8_t> tracked(
            static_cast<std::size_t>(m_) * static_cast<std::size_t>(m_), 0);
        for (std::size_t i = 0; i < rows; ++i) {
            const BinaryMask bin = binary(live_[i].logits, m_);
            add_cells(bin, tracked, m_);
            for (std::size_t j = 0; j < cols; ++j) {
                const double iou = mask_iou(bin, det_bin[j], m_);
                if (iou < config_.match_iou) continue;
                const double w = config_.appearance_weight;
                weights[i * cols + j] = (1 - w) * iou + w * cosine(live_[i].embedding, det_look[j]);
            }
        }
        std::vector<bool> matched(cols, false);
        for (const auto& [i, j] : core::max_weight_assignment(weights, rows, cols)) {
            Track& t = live_[i];
            t.logits = masks[j];
            t.score = std::max(t.score, detections[j].score);
            t.unconfirmed = 0;
            matched[j] = true;
        }
        add_new_tracks(detections, masks, det_bin, matched, tracked);
    }

    // SAM-Track's rule for new objects: a detection mask at least min_new_fraction outside the
    // masks already tracked (and those started this frame), and at least min_area.
    void add_new_tracks(const std::vector<Detection2D>& detections,
                        std::vector<std::vector<float>>& masks,
                        const std::vector<BinaryMask>& det_bin,
                        const std::vector<bool>& matched,
                        std::vector<std::uint8_t>& tracked) {
        for (std::size_t j = 0; j < detections.size(); ++j) {
            if (matched[j]) continue;
            const std::size_t area = det_bin[j].count;
            const std::size_t outside = overlap_count(det_bin[j], tracked, m_, false);
            if (static_cast<double>(area) < min_cells_ ||
                static_cast<double>(outside) < config_.min_new_fraction * static_cast<double>(area))
                continue;
            if (static_cast<int>(live_.size()) >= config_.max_tracks) break;
            Track t;
            t.prompt = detections[j].prompt;
            t.score = detections[j].score;
            t.logits = std::move(masks[j]);
            live_.push_back(std::move(t));
            add_cells(det_bin[j], tracked, m_);
        }
    }

    // Ownership, then per track: visible (box, appearance) or lost; ended tracks leave.
    std::vector<TrackMask> settle(MaskPrompter& prompter, bool detection_frame) {
        std::vector<const std::vector<float>*> all;
        for (const Track& t : live_)
            all.push_back(&t.logits);
        const std::vector<std::uint16_t> owner =
            owner_map(all, static_cast<std::size_t>(m_) * static_cast<std::size_t>(m_));
        const std::vector<Owned> owned = owned_boxes(owner, live_.size(), m_);
        mask_.assign(owner.size(), 0);
        mask_set_.clear();
        std::vector<Track> kept;
        for (std::size_t i = 0; i < live_.size(); ++i) {
            Track& t = live_[i];
            const Owned& o = owned[i + 1];
            if (static_cast<double>(o.count) >= min_cells_) {
                if (t.id == 0) {
                    if (next_id_ == 65535) continue;  // ids exhausted (uint16 masks)
                    t.id = next_id_++;
                }
                t.previous_box = t.box;
                t.has_previous = t.frames > 0;
                t.box = {static_cast<float>(o.x0), static_cast<float>(o.y0),
                         static_cast<float>(o.x1 + 1), static_cast<float>(o.y1 + 1)};
                t.visible = true;
                t.lost = 0;
                add_appearance(t, prompter.appearance(owned_mask(owner, o, i + 1)));
                ++t.frames;
            } else {
                if (t.id == 0) continue;  // a new detection that owns nothing: no track
                t.visible = false;
                ++t.lost;
            }
            const bool unconfirmed = detection_frame && config_.unconfirmed_detections > 0 &&
                                     t.unconfirmed >= config_.unconfirmed_detections;
            if (t.lost > config_.lost_frames || unconfirmed) {
                ended_.push_back(record(t));
                continue;
            }
            kept.push_back(std::move(t));
        }
        live_ = std::move(kept);
        std::vector<TrackMask> out;
        for (const Track& t : live_)
            if (t.visible && t.lost == 0) out.push_back({t.id, t.prompt, t.logits, t.box});
        std::sort(out.begin(), out.end(),
                  [](const TrackMask& a, const TrackMask& b) { return a.id < b.id; });
        return out;
    }

    static void add_appearance(Track& t, const std::vector<float>& look) {
        if (look.empty()) return;
        if (t.embedding_sum.size() != look.size()) t.embedding_sum.assign(look.size(), 0.0);
        double norm = 0;
        for (std::size_t k = 0; k < look.size(); ++k) {
            t.embedding_sum[k] += look[k];
            norm += t.embedding_sum[k] * t.embedding_sum[k];
        }
        norm = std::sqrt(norm);
        t.embedding.resize(look.size());
        for (std::size_t k = 0; k < look.size(); ++k)
            t.embedding[k] = norm > 0 ? static_cast<float>(t.embedding_sum[k] / norm) : 0.0F;
    }

    static TrackRecord record(const Track& t) {
        return {t.id, t.prompt, t.score, t.embedding, t.frames};
    }

    // The cells owned by `who` as an M x M mask: mask_ (all zero between calls) is set inside
    // the owner's box only, and cleared again on the next call.
    const std::vector<std::uint8_t>& owned_mask(const std::vector<std::uint16_t>& owner,
                                                const Owned& o,
                                                std::size_t who) {
        const auto m = static_cast<std::size_t>(m_);
        for (const std::size_t c : mask_set_)
            mask_[c] = 0;
        mask_set_.clear();
        for (auto y = static_cast<std::size_t>(o.y0); y <= static_cast<std::size_t>(o.y1); ++y)
            for (auto x = static_cast<std::size_t>(o.x0); x <= static_cast<std::size_t>(o.x1); ++x)
                if (owner[y * m + x] == who) {
                    mask_[y * m + x] = 1;
                    mask_set_.push_back(y * m + x);
                }
        return mask_;
    }

    TrackerConfig config_;
    int m_;
    std::vector<std::uint8_t> mask_;     ///< owned_mask's scratch
    std::vector<std::size_t> mask_set_;  ///< its cells set
    double min_cells_;
    std::vector<Track> live_;
    std::vector<TrackRecord> ended_;
    std::uint16_t next_id_ = 1;
};

}  // namespace

std::vector<std::uint16_t> owner_map(const std::vector<const std::vector<float>*>& masks,
                                     std::size_t cells) {
    std::vector<std::uint16_t> owner(cells, 0);
    std::vector<float> best(cells, 0.0F);
    for (std::size_t k = 0; k < masks.size(); ++k) {
        const float* m = masks[k]->data();
        const auto who = static_cast<std::uint16_t>(k + 1);
        std::size_t c = 0;
#if defined(__SSE2__)
        // Four cells tested at once: a mask's logits beat the best so far on its object only,
        // so most steps take nothing (the same comparisons, so the same map).
        for (; c + 4 <= cells; c += 4) {
            if (!_mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(m + c), _mm_loadu_ps(best.data() + c))))
                continue;
            for (std::size_t i = c; i < c + 4; ++i)
                if (m[i] > best[i]) {
                    best[i] = m[i];
                    owner[i] = who;
                }
        }
#endif
        for (; c < cells; ++c) {
            if (m[c] > best[c]) {
                best[c] = m[c];
                owner[c] = who;
            }
        }
    }
    return owner;
}

std::unique_ptr<MaskTracker> make_mask_tracker(const TrackerConfig& config,
                                               int mask_size,
                                               double image_area_cells) {
    return std::make_unique<RedetectTracker>(config, mask_size, image_area_cells);
}

}  // namespace zopp::vision
