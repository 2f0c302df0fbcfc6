// SPDX-License-Identifier: MIT
#include "zopp/eval/box_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "zopp/core/taxonomy.hpp"
#include "zopp/eval/detection.hpp"

namespace zopp::eval {

namespace {

struct FrameSet {
    std::vector<core::TrackBox> truth;  ///< with points
    std::vector<core::TrackBox> none;   ///< truth boxes without points (don't care)
    std::vector<core::TrackBox> pred;
};

std::map<std::size_t, FrameSet> by_frame(const std::vector<core::Track>& truth,
                                         const std::vector<core::Track>& predictions,
                                         const std::string& group) {
    std::map<std::size_t, FrameSet> frames;
    for (const core::Track& t : truth) {
        if (core::detection_group(t.class_id) != group) continue;
        for (const core::TrackBox& b : t.boxes)
            (b.num_points > 0 ? frames[b.frame].truth : frames[b.frame].none).push_back(b);
    }
    for (const core::Track& t : predictions) {
        if (core::detection_group(t.class_id) != group) continue;
        for (const core::TrackBox& b : t.boxes)
            frames[b.frame].pred.push_back(b);
    }
    return frames;
}

// The box with z collapsed to one shared slab: its 3D IoU is the BEV IoU.
core::Box3 flat(core::Box3 b) {
    b.center.z() = 0.0;
    b.size.z() = 1.0;
    return b;
}

EvalBox eval_box(const core::TrackBox& b, bool bev) {
    EvalBox e;
    e.box = bev ? flat(b.box) : b.box;
    e.score = b.score;
    e.difficulty = 1;  // every truth box with points counts at level 0
    return e;
}

// The bucket of the truth box nearest a prediction (BEV centre, within 2 m), or kAllBuckets when
// none is that near: a bucket's AP leaves out the predictions of another bucket's objects.
std::size_t prediction_bucket(const FrameSet& s, const core::TrackBox& p) {
    double best = 2.0;
    std::size_t bucket = kAllBuckets;
    for (const core::TrackBox& g : s.truth) {
        const double d = (g.box.center.head<2>() - p.box.center.head<2>()).norm();
        if (d < best) {
            best = d;
            bucket = point_bucket(g.num_points);
        }
    }
    return bucket;
}

double average_precision(const std::map<std::size_t, FrameSet>& frames,
                         std::size_t bucket,
                         double iou,
                         bool bev) {
    std::vector<FrameBoxes> all;
    for (const auto& [f, s] : frames) {
        FrameBoxes fb;
        for (const core::TrackBox& b : s.truth) {
            const bool in = bucket == kAllBuckets || point_bucket(b.num_points) == bucket;
            (in ? fb.gt : fb.ignore).push_back(eval_box(b, bev));
        }
        for (const core::TrackBox& b : s.none)
            fb.ignore.push_back(eval_box(b, bev));
        for (const core::TrackBox& b : s.pred) {
            const std::size_t pb = prediction_bucket(s, b);
            if (bucket == kAllBuckets || pb == bucket || pb == kAllBuckets)
                fb.pred.push_back(eval_box(b, bev));
        }
        all.push_back(std::move(fb));
    }
    DetectionConfig config;
    config.iou_threshold = iou;
    return evaluate_detection(all, config).level[0].ap;
}

// One-to-one pairs (truth index, prediction index) of a frame, greedy by increasing BEV centre
// distance, closer than max_m.
std::vector<std::pair<std::size_t, std::size_t>> nearest_pairs(const FrameSet& s, double max_m) {
    std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> d;
    for (std::size_t g = 0; g < s.truth.size(); ++g) {
        for (std::size_t p = 0; p < s.pred.size(); ++p) {
            const double dist =
                (s.truth[g].box.center.head<2>() - s.pred[p].box.center.head<2>()).norm();
            if (dist < max_m) d.push_back({dist, {g, p}});
        }
    }
    std::sort(d.begin(), d.end());
    std::vector<char> used_g(s.truth.size(), 0), used_p(s.pred.size(), 0);
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (const auto& [dist, gp] : d) {
        if (used_g[gp.first] || used_p[gp.second]) continue;
        used_g[gp.first] = used_p[gp.second] = 1;
        out.push_back(gp);
    }
    return out;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

// Yaw error of the box axis, mod 180 degrees, in [-90, 90).
double axis_error_deg(double pred_rad, double truth_rad) {
    double d = std::fmod(pred_rad - truth_rad, std::numbers::pi);
    if (d >= 0.5 * std::numbers::pi) d -= std::numbers::pi;
    if (d < -0.5 * std::numbers::pi) d += std::numbers::pi;
    return d * 180.0 / std::numbers::pi;
}

void distance_figures(const std::map<std::size_t, FrameSet>& frames,
                      std::size_t bucket,
                      BucketAccuracy& a) {
    const auto in = [bucket](const core::TrackBox& b) {
        return bucket == kAllBuckets || point_bucket(b.num_points) == bucket;
    };
    std::size_t within1 = 0, within2 = 0;
    std::array<std::vector<double>, 6> err;
    std::size_t over30 = 0;
    for (const auto& [f, s] : frames) {
        for (const core::TrackBox& b : s.truth)
            a.num_gt += in(b) ? 1U : 0U;
        for (const auto& [g, p] : nearest_pairs(s, 1.0))
            within1 += in(s.truth[g]) ? 1U : 0U;
        for (const auto& [g, p] : nearest_pairs(s, 2.0)) {
            const core::Box3& t = s.truth[g].box;
            const core::Box3& q = s.pred[p].box;
            if (!in(s.truth[g])) continue;
            ++within2;
            err[0].push_back(q.size.x() - t.size.x());
            err[1].push_back(q.size.y() - t.size.y());
            err[2].push_back(q.size.z() - t.size.z());
            err[3].push_back((q.center.z() - 0.5 * q.size.z()) - (t.center.z() - 0.5 * t.size.z()));
            err[4].push_back((q.center.z() + 0.5 * q.size.z()) - (t.center.z() + 0.5 * t.size.z()));
            err[5].push_back(axis_error_deg(q.heading_rad, t.heading_rad));
            over30 += std::abs(err[5].back()) > 30.0 ? 1U : 0U;
        }
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, a.num_gt));
    a.recall_1m = static_cast<double>(within1) / n;
    a.recall_2m = static_cast<double>(within2) / n;
    a.matched = within2;
    a.median = {median(err[0]), median(err[1]), median(err[2]),
                median(err[3]), median(err[4]), median(err[5])};
    a.yaw_over_30 = within2 > 0 ? static_cast<double>(over30) / static_cast<double>(within2) : 0.0;
}

}  // namespace

std::size_t point_bucket(std::size_t num_points) {
    if (num_points < kPointBucketEdges[0]) return 0;
    return num_points < kPointBucketEdges[1] ? 1 : 2;
}

GroupAccuracy box_accuracy(const std::vector<core::Track>& truth,
                           const std::vector<core::Track>& predictions,
                           const std::string& group) {
    const std::map<std::size_t, FrameSet> frames = by_frame(truth, predictions, group);
    GroupAccuracy out;
    for (std::size_t b = 0; b <= kAllBuckets; ++b) {
        BucketAccuracy& a = out[b];
        distance_figures(frames, b, a);
        if (a.num_gt == 0) continue;
        a.ap3d_07 = average_precision(frames, b, 0.7, false);
        a.ap3d_05 = average_precision(frames, b, 0.5, false);
        a.bev_07 = average_precision(frames, b, 0.7, true);
        a.bev_05 = average_precision(frames, b, 0.5, true);
    }
    return out;
}

}  // namespace zopp::eval
