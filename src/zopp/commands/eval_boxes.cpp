// SPDX-License-Identifier: MIT
// The det and track tasks: boxes.json against gt/boxes.json, per detection group (Waymo IoU
// AP/APH, nuScenes distance AP, CLEAR MOT and HOTA, motion-state accuracy).
#include <map>

#include <tbb/parallel_for.h>

#include "zopp/commands/eval_tasks.hpp"
#include "zopp/commands/metrics_curves.hpp"
#include "zopp/core/taxonomy.hpp"
#include "zopp/eval/camera_fov.hpp"
#include "zopp/eval/detection.hpp"
#include "zopp/eval/distance_detection.hpp"
#include "zopp/eval/motion_accuracy.hpp"
#include "zopp/eval/tracking.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp::commands::detail {
namespace {

constexpr std::uint32_t kLevel2MaxPoints = 5;  // Waymo kDetectionLevel2NumPointsThreshold

// Waymo's official IoU thresholds: vehicle 0.7, every other group 0.5.
double group_iou_threshold(const std::string& group) {
    return group == "vehicle" ? 0.7 : 0.5;
}

// Boxes of each detection group, per frame. Ground truth without LiDAR points is dropped and
// gets its Waymo difficulty where none is given.
using GroupFrames = std::map<std::string, std::vector<eval::FrameBoxes>>;
using MotionById = std::map<std::uint32_t, core::MotionState>;

void add_tracks(const std::vector<core::Track>& tracks,
                std::size_t frame_count,
                bool is_gt,
                bool waymo_strict,
                GroupFrames& groups) {
    for (const core::Track& track : tracks) {
        const std::string group(core::detection_group(track.class_id));
        auto [it, inserted] = groups.try_emplace(group);
        if (inserted) it->second.resize(frame_count);
        for (const core::TrackBox& box : track.boxes) {
            eval::EvalBox e{box.box, box.score, box.difficulty, track.id};
            if (is_gt) {
                if (box.num_points == 0) {  // Waymo drops it; zopp keeps it as don't-care
                    if (!waymo_strict) it->second[box.frame].ignore.push_back(e);
                    continue;
                }
                if (e.difficulty == 0) e.difficulty = box.num_points <= kLevel2MaxPoints ? 2 : 1;
                e.score = 1.0;
                it->second[box.frame].gt.push_back(e);
            } else {
                it->second[box.frame].pred.push_back(e);
            }
        }
    }
}

// Undefined values (no ground truth at that level or in that shard) are null, not 0.
Json level_json(const eval::LevelMetrics& m, bool with_recall) {
    const auto value = [&](double v) { return m.num_gt == 0 ? Json(nullptr) : Json(v); };
    Json j = {{"ap", value(m.ap)}, {"aph", value(m.aph)}};
    if (with_recall) j["recall"] = value(m.recall);
    return j;
}

// The ground truth's groups (those with ground truth, in name order) with the predictions of
// the same group beside them. Predictions of a group without ground truth are not scored (its
// AP is undefined).
std::vector<std::string> pair_groups(const std::vector<core::Track>& gt_tracks,
                                     const std::vector<core::Track>& pred_tracks,
                                     std::size_t frame_count,
                                     bool waymo_strict,
                                     GroupFrames& groups) {
    add_tracks(gt_tracks, frame_count, true, waymo_strict, groups);
    GroupFrames pred_groups;
    add_tracks(pred_tracks, frame_count, false, waymo_strict, pred_groups);
    std::vector<std::string> names;
    for (auto& [group, frames] : groups) {
        std::size_t num_gt = 0;
        for (const auto& f : frames)
            num_gt += f.gt.size();
        if (num_gt == 0) continue;
        names.push_back(group);
        const auto pred = pred_groups.find(group);
        if (pred == pred_groups.end()) continue;
        for (std::size_t i = 0; i < frame_count; ++i)
            frames[i].pred = pred->second[i].pred;
    }
    return names;
}

Json distance_json(const eval::DistanceMetrics& d) {
    Json distance = Json::object();
    for (std::size_t i = 0; i < d.thresholds_m.size(); ++i)
        distance[io::number_text(d.thresholds_m[i])] = {{"ap", d.ap[i]}, {"recall", d.recall[i]}};
    distance["mean"] = {{"ap", d.mean_ap}, {"recall", d.mean_recall}};
    return distance;
}

Json detection_json(const std::vector<eval::FrameBoxes>& frames, double threshold) {
    const eval::DetectionMetrics m = eval::evaluate_detection(frames, {threshold, 101, 0.05});
    Json range = Json::object();
    const char* shard_names[3] = {"0-30", "30-50", "50+"};
    for (std::size_t s = 0; s < 3; ++s) {
        range[shard_names[s]] = {{"l1", level_json(m.range[s][0], false)},
                                 {"l2", level_json(m.range[s][1], false)},
                                 {"num_gt", m.range[s][1].num_gt}};
    }
    Json det = {
        {"iou", {{"l1", level_json(m.level[0], true)}, {"l2", level_json(m.level[1], true)}}},
        {"distance", distance_json(eval::evaluate_distance_detection(frames, {}))},
        {"range", range},
        {"num_gt", {{"l1", m.level[0].num_gt}, {"l2", m.level[1].num_gt}}},
        {"iou_threshold", threshold}};
    // For the report's charts (docs/metrics.md): PR curves and box-error histograms.
    det["pr"] = pr_curves_json(m, {threshold, 101, 0.05});
    det["errors"] = box_errors_json(frames);
    return det;
}

Json tracking_json(const std::vector<eval::FrameBoxes>& frames,
                   double threshold,
                   const MotionById& gt_motion,
                   const MotionById& pred_motion) {
    const eval::TrackingMetrics t = eval::evaluate_tracking(frames, {threshold, 101});
    Json track = {{"mota", t.mota},
                  {"motp", t.motp},
                  {"id_switches", t.id_switches},
                  {"hota", t.hota},
                  {"deta", t.deta},
                  {"assa", t.assa},
                  {"misses", t.misses},
                  {"false_positives", t.false_positives},
                  {"num_gt", t.num_gt},
                  {"score_cutoff", t.score_cutoff}};
    // Motion state (zopp's metric, docs/metrics.md): null when no track matched.
    const eval::MotionAccuracy motion =
        eval::evaluate_motion_accuracy(frames, gt_motion, pred_motion);
    track["motion_accuracy"] = motion.matched_tracks == 0 ? Json(nullptr) : Json(motion.accuracy);
    track["motion_matched_tracks"] = motion.matched_tracks;
    return track;
}

MotionById motion_by_id(const std::vector<core::Track>& tracks) {
    MotionById motion;
    for (const core::Track& t : tracks)
        motion[t.id] = t.motion;
    return motion;
}

}  // namespace

Json evaluate_boxes(const std::vector<core::Track>& all_gt_tracks,
                    const std::vector<core::Track>& all_pred_tracks,
                    std::size_t frame_count,
                    bool det,
                    bool track,
                    bool waymo_strict,
                    std::span<const core::CameraSensor> fov_cameras,
                    const std::string& suffix) {
    const std::vector<core::Track> gt_tracks =
        fov_cameras.empty() ? all_gt_tracks
                            : eval::tracks_in_camera_fov(all_gt_tracks, fov_cameras);
    const std::vector<core::Track> pred_tracks =
        fov_cameras.empty() ? all_pred_tracks
                            : eval::tracks_in_camera_fov(all_pred_tracks, fov_cameras);
    GroupFrames groups;
    const std::vector<std::string> names =
        pair_groups(gt_tracks, pred_tracks, frame_count, waymo_strict, groups);
    const MotionById gt_motion = motion_by_id(gt_tracks);
    const MotionById pred_motion = motion_by_id(pred_tracks);
    std::vector<Json> det_json(names.size());
    std::vector<Json> track_json(names.size());
    tbb::parallel_for(std::size_t{0}, names.size(), [&](std::size_t g) {
        const std::vector<eval::FrameBoxes>& frames = groups.at(names[g]);
        const double threshold = group_iou_threshold(names[g]);
        if (det) det_json[g] = detection_json(frames, threshold);
        if (track) track_json[g] = tracking_json(frames, threshold, gt_motion, pred_motion);
    });
    Json out = Json::object();
    const std::string det_key = "det" + suffix;
    const std::string track_key = "track" + suffix;
    for (std::size_t g = 0; g < names.size(); ++g) {
        if (det) out[det_key][names[g]] = det_json[g];
        if (track) out[track_key][names[g]] = track_json[g];
    }
    if (det && !out.contains(det_key)) out[det_key] = Json::object();
    if (track && !out.contains(track_key)) out[track_key] = Json::object();
    return out;
}

}  // namespace zopp::commands::detail
