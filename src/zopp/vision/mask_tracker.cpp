// SPDX-License-Identifier: MIT
#include "zopp/vision/mask_tracker.hpp"

#include <algorithm>
#include <cmath>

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

std::vector<std::uint8_t> binary(const std::vector<float>& logits) {
    std::vector<std::uint8_t> mask(logits.size());
    for (std::size_t i = 0; i < logits.size(); ++i)
        mask[i] = logits[i] > 0.0F ? 1 : 0;
    return mask;
}

double mask_iou(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    std::size_t inter = 0;
    std::size_t uni = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        inter += static_cast<std::size_t>(a[i] & b[i]);
        uni += static_cast<std::size_t>(a[i] | b[i]);
    }
    return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

double cosine(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.empty() || b.empty() || a.size() != b.size()) return 0.5;  // unknown: neutral
    double dot = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        dot += static_cast<double>(a[i]) * b[i];
    return std::max(0.0, dot);
}

// The owned cells' bounding box and count.
std::pair<BoxF, std::size_t> owned_box(const std::vector<std::uint16_t>& owner,
                                       std::uint16_t who,
                                       int m) {
    int x0 = m;
    int y0 = m;
    int x1 = -1;
    int y1 = -1;
    std::size_t count = 0;
    for (int y = 0; y < m; ++y) {
        for (int x = 0; x < m; ++x) {
            if (owner[static_cast<std::size_t>(y * m + x)] != who) continue;
            ++count;
            x0 = std::min(x0, x);
            y0 = std::min(y0, y);
            x1 = std::max(x1, x);
            y1 = std::max(y1, y);
        }
    }
    if (!count) return {{}, 0};
    return {{static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1 + 1),
             static_cast<float>(y1 + 1)},
            count};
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
        std::vector<std::vector<std::uint8_t>> det_bin;
        std::vector<std::vector<float>> det_look;
        for (const std::vector<float>& m : masks) {
            det_bin.push_back(binary(m));
            det_look.push_back(prompter.appearance(det_bin.back()));
        }
        const std::size_t rows = live_.size();
        const std::size_t cols = detections.size();
        std::vector<double> weights(rows * cols, 0.0);
        std::vector<std::uint8_t> tracked(
            static_cast<std::size_t>(m_) * static_cast<std::size_t>(m_), 0);
        for (std::size_t i = 0; i < rows; ++i) {
            const std::vector<std::uint8_t> bin = binary(live_[i].logits);
            for (std::size_t c = 0; c < tracked.size(); ++c)
                tracked[c] |= bin[c];
            for (std::size_t j = 0; j < cols; ++j) {
                const double iou = mask_iou(bin, det_bin[j]);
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
                        const std::vector<std::vector<std::uint8_t>>& det_bin,
                        const std::vector<bool>& matched,
                        std::vector<std::uint8_t>& tracked) {
        for (std::size_t j = 0; j < detections.size(); ++j) {
            if (matched[j]) continue;
            std::size_t area = 0;  // (summing uint8 into size_t: no sign change)
            std::size_t outside = 0;
            for (std::size_t c = 0; c < tracked.size(); ++c) {
                area += det_bin[j][c];
                outside += static_cast<std::size_t>(det_bin[j][c] & (tracked[c] ^ 1));
            }
            if (static_cast<double>(area) < min_cells_ ||
                static_cast<double>(outside) < config_.min_new_fraction * static_cast<double>(area))
                continue;
            if (static_cast<int>(live_.size()) >= config_.max_tracks) break;
            Track t;
            t.prompt = detections[j].prompt;
            t.score = detections[j].score;
            t.logits = std::move(masks[j]);
            live_.push_back(std::move(t));
            for (std::size_t c = 0; c < tracked.size(); ++c)
                tracked[c] |= det_bin[j][c];
        }
    }

    // Ownership, then per track: visible (box, appearance) or lost; ended tracks leave.
    std::vector<TrackMask> settle(MaskPrompter& prompter, bool detection_frame) {
        std::vector<const std::vector<float>*> all;
        for (const Track& t : live_)
            all.push_back(&t.logits);
        const std::vector<std::uint16_t> owner =
            owner_map(all, static_cast<std::size_t>(m_) * static_cast<std::size_t>(m_));
        std::vector<Track> kept;
        for (std::size_t i = 0; i < live_.size(); ++i) {
            Track& t = live_[i];
            const auto [box, count] = owned_box(owner, static_cast<std::uint16_t>(i + 1), m_);
            if (static_cast<double>(count) >= min_cells_) {
                if (t.id == 0) {
                    if (next_id_ == 65535) continue;  // ids exhausted (uint16 masks)
                    t.id = next_id_++;
                }
                t.previous_box = t.box;
                t.has_previous = t.frames > 0;
                t.box = box;
                t.visible = true;
                t.lost = 0;
                std::vector<std::uint8_t> mask(owner.size());
                for (std::size_t c = 0; c < owner.size(); ++c)
                    mask[c] = owner[c] == i + 1 ? 1 : 0;
                add_appearance(t, prompter.appearance(mask));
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

    TrackerConfig config_;
    int m_;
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
        const std::vector<float>& m = *masks[k];
        for (std::size_t c = 0; c < cells; ++c) {
            if (m[c] > best[c]) {
                best[c] = m[c];
                owner[c] = static_cast<std::uint16_t>(k + 1);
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
