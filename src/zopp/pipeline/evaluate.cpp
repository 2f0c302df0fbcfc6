// SPDX-License-Identifier: MIT
#include "zopp/pipeline/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <span>

#include <tbb/parallel_for.h>

#include "zopp/core/taxonomy.hpp"
#include "zopp/eval/association_metrics.hpp"
#include "zopp/eval/camera_fov.hpp"
#include "zopp/eval/distance_detection.hpp"
#include "zopp/eval/motion_accuracy.hpp"
#include "zopp/eval/occupancy_metrics.hpp"
#include "zopp/eval/segmentation.hpp"
#include "zopp/eval/tracking.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/fingerprint.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/metrics_curves.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/pipeline/run_record.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;
constexpr std::uint32_t kLevel2MaxPoints = 5;  // Waymo kDetectionLevel2NumPointsThreshold

// Waymo's official IoU thresholds: vehicle 0.7, every other group 0.5.
double group_iou_threshold(const std::string& group) {
    return group == "vehicle" ? 0.7 : 0.5;
}

// Boxes of each detection group, per frame. Ground truth without LiDAR points is dropped and
// gets its Waymo difficulty where none is given.
using GroupFrames = std::map<std::string, std::vector<eval::FrameBoxes>>;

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

// Detection and tracking of one region: everything ("det", "track") or, with fov_cameras, only
// the cameras' field of view (the paper's dagger: "det_camera", "track_camera").
Json evaluate_boxes(const std::vector<core::Track>& all_gt_tracks,
                    const std::vector<core::Track>& all_pred_tracks,
                    std::size_t frame_count,
                    bool det,
                    bool track,
                    bool waymo_strict,
                    std::span<const core::CameraSensor> fov_cameras,
                    const std::string& suffix) {
    GroupFrames groups;
    const std::vector<core::Track> gt_tracks =
        fov_cameras.empty() ? all_gt_tracks
                            : eval::tracks_in_camera_fov(all_gt_tracks, fov_cameras);
    add_tracks(gt_tracks, frame_count, true, waymo_strict, groups);
    // Predictions of a group without ground truth are not scored (its AP is undefined).
    GroupFrames pred_groups;
    const std::vector<core::Track> pred_tracks =
        fov_cameras.empty() ? all_pred_tracks
                            : eval::tracks_in_camera_fov(all_pred_tracks, fov_cameras);
    add_tracks(pred_tracks, frame_count, false, waymo_strict, pred_groups);
    std::map<std::uint32_t, core::MotionState> gt_motion, pred_motion;
    for (const core::Track& t : gt_tracks)
        gt_motion[t.id] = t.motion;
    for (const core::Track& t : pred_tracks)
        pred_motion[t.id] = t.motion;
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
    std::vector<Json> det_json(names.size());
    std::vector<Json> track_json(names.size());
    tbb::parallel_for(std::size_t{0}, names.size(), [&](std::size_t g) {
        const std::vector<eval::FrameBoxes>& frames = groups.at(names[g]);
        const double threshold = group_iou_threshold(names[g]);
        if (det) {
            const eval::DetectionMetrics m =
                eval::evaluate_detection(frames, {threshold, 101, 0.05});
            const eval::DistanceMetrics d = eval::evaluate_distance_detection(frames, {});
            Json distance = Json::object();
            for (std::size_t i = 0; i < d.thresholds_m.size(); ++i) {
                distance[io::number_text(d.thresholds_m[i])] = {{"ap", d.ap[i]},
                                                                {"recall", d.recall[i]}};
            }
            distance["mean"] = {{"ap", d.mean_ap}, {"recall", d.mean_recall}};
            Json range = Json::object();
            const char* shard_names[3] = {"0-30", "30-50", "50+"};
            for (std::size_t s = 0; s < 3; ++s) {
                range[shard_names[s]] = {{"l1", level_json(m.range[s][0], false)},
                                         {"l2", level_json(m.range[s][1], false)},
                                         {"num_gt", m.range[s][1].num_gt}};
            }
            det_json[g] = {
                {"iou",
                 {{"l1", level_json(m.level[0], true)}, {"l2", level_json(m.level[1], true)}}},
                {"distance", distance},
                {"range", range},
                {"num_gt", {{"l1", m.level[0].num_gt}, {"l2", m.level[1].num_gt}}},
                {"iou_threshold", threshold}};
            // For the report's charts (docs/metrics.md): PR curves and box-error histograms.
            det_json[g]["pr"] = pr_curves_json(m, {threshold, 101, 0.05});
            det_json[g]["errors"] = box_errors_json(frames);
        }
        if (track) {
            const eval::TrackingMetrics t = eval::evaluate_tracking(frames, {threshold, 101});
            track_json[g] = {{"mota", t.mota},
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
            track_json[g]["motion_accuracy"] =
                motion.matched_tracks == 0 ? Json(nullptr) : Json(motion.accuracy);
            track_json[g]["motion_matched_tracks"] = motion.matched_tracks;
        }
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

Json class_iou_json(const std::array<eval::ClassIoU, core::kNumClasses>& per_class,
                    bool skip_free) {
    Json iou = Json::object();
    for (std::size_t c = skip_free ? 1 : 0; c < core::kNumClasses; ++c) {
        if (!per_class[c].present) continue;
        const std::string name =
            c == 0 ? "free" : std::string(core::class_name(static_cast<core::ClassId>(c)));
        iou[name] = per_class[c].iou;
    }
    return iou;
}

// Which points of a frame some camera sees (the paper's dagger setting).
std::vector<std::uint8_t> points_in_view(const io::SequenceReader& sequence, std::size_t frame) {
    std::vector<std::uint8_t> in_view;
    const core::SequenceInfo& info = sequence.info();
    std::vector<core::SE3> T_camera_vehicle;
    for (const core::CameraSensor& camera : info.cameras)
        T_camera_vehicle.push_back(camera.T_vehicle_camera.inverse());
    for (std::size_t l = 0; l < info.lidars.size(); ++l) {
        const core::PointCloud cloud = sequence.read_lidar(frame, l);
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Eigen::Vector3f p = cloud.xyz(i);
            std::uint8_t seen = 0;
            for (std::size_t c = 0; c < info.cameras.size() && !seen; ++c) {
                const auto pixel = info.cameras[c].model.project(T_camera_vehicle[c] * p);
                seen = pixel && info.cameras[c].model.in_image(*pixel) ? 1 : 0;
            }
            in_view.push_back(seen);
        }
    }
    return in_view;
}

// The seg confusion matrices of a sequence (or, merged, of a dataset).
struct PointsTotals {
    eval::ConfusionMatrix all;
    eval::ConfusionMatrix in_view;
    bool with_cameras = false;
};

PointsTotals accumulate_points(const io::SequenceReader& sequence,
                               const std::filesystem::path& gt_dir,
                               const std::filesystem::path& pred_dir,
                               bool show_progress) {
    const std::size_t n = sequence.frame_count();
    std::vector<eval::ConfusionMatrix> all(n);
    std::vector<eval::ConfusionMatrix> in_view(n);
    ProgressBar progress("eval seg", n, show_progress);
    for_frames(n, &progress, [&](std::size_t f) {
        try {
            std::size_t num_points = 0;
            for (const core::LidarSensor& lidar : sequence.info().lidars) {
                num_points +=
                    std::filesystem::file_size(io::lidar_file(sequence.path(), f, lidar.name)) /
                    sizeof(core::PointXYZI);
            }
            const std::string name = io::frame_stem(f) + ".bin";
            const auto gt = io::read_point_labels(gt_dir / "points" / name, num_points);
            const auto pred = io::read_point_labels(pred_dir / "points" / name, num_points);
            eval::accumulate_segmentation(gt, pred, {}, all[f]);
            if (!sequence.info().cameras.empty()) {
                eval::accumulate_segmentation(gt, pred, points_in_view(sequence, f), in_view[f]);
            }
        } catch (const std::filesystem::filesystem_error& error) {
            throw io::InputError(error.path1(), "cannot read: " + error.code().message());
        }
    });
    progress.finish();
    PointsTotals totals;
    totals.with_cameras = !sequence.info().cameras.empty();
    for (std::size_t f = 0; f < n; ++f) {
        totals.all.merge(all[f]);
        totals.in_view.merge(in_view[f]);
    }
    return totals;
}

Json points_json(const PointsTotals& totals) {
    const eval::SegmentationMetrics m = eval::segmentation_metrics(totals.all);
    Json out = {{"seg",
                 {{"miou", m.miou},
                  {"iou", class_iou_json(m.per_class, true)},
                  {"num_points", m.num_points}}}};
    if (totals.with_cameras) {
        const eval::SegmentationMetrics v = eval::segmentation_metrics(totals.in_view);
        out["seg_camera"] = {{"miou", v.miou},
                             {"iou", class_iou_json(v.per_class, true)},
                             {"num_points", v.num_points}};
    }
    return out;
}

Json evaluate_points(const io::SequenceReader& sequence,
                     const std::filesystem::path& gt_dir,
                     const std::filesystem::path& pred_dir,
                     bool show_progress) {
    return points_json(accumulate_points(sequence, gt_dir, pred_dir, show_progress));
}

// Adds part into total, in call order (a reproducible floating-point sum).
void merge_occupancy(const eval::OccupancyAccumulator& part, eval::OccupancyAccumulator& total) {
    total.confusion.merge(part.confusion);
    for (std::size_t c = 0; c < core::kNumClasses; ++c)
        total.unknown_misses[c] += part.unknown_misses[c];
    total.flow_error_sum += part.flow_error_sum;
    total.flow_voxels += part.flow_voxels;
}

// Each frame's accumulator: summed in frame order by the caller (a reproducible sum, the same
// for one sequence and for a dataset pooled frame after frame).
std::vector<eval::OccupancyAccumulator> occupancy_per_frame(std::size_t n,
                                                            const std::filesystem::path& gt_dir,
                                                            const std::filesystem::path& pred_dir,
                                                            bool show_progress) {
    std::vector<eval::OccupancyAccumulator> per_frame(n);
    ProgressBar progress("eval occ", n, show_progress);
    for_frames(n, &progress, [&](std::size_t f) {
        const std::string name = io::frame_stem(f) + ".npz";
        const core::OccupancyGrid gt = io::read_occupancy(gt_dir / "occupancy" / name);
        const core::OccupancyGrid pred = io::read_occupancy(pred_dir / "occupancy" / name);
        if (gt.dims != pred.dims) {
            throw io::InputError(pred_dir / "occupancy" / name,
                                 "grid is " + std::to_string(pred.dims[0]) + "x" +
                                     std::to_string(pred.dims[1]) + "x" +
                                     std::to_string(pred.dims[2]) + ", the ground truth's is " +
                                     std::to_string(gt.dims[0]) + "x" + std::to_string(gt.dims[1]) +
                                     "x" + std::to_string(gt.dims[2]));
        }
        eval::accumulate_occupancy(gt, pred, per_frame[f]);
    });
    progress.finish();
    return per_frame;
}

Json occupancy_json(const eval::OccupancyAccumulator& total) {
    const eval::OccupancyMetrics m = eval::occupancy_metrics(total);
    return {{"occ",
             {{"miou", m.miou},
              {"iou", class_iou_json(m.per_class, false)},
              {"flow_epe", m.flow_epe},
              {"flow_voxels", m.flow_voxels}}}};
}

Json evaluate_occupancy(std::size_t n,
                        const std::filesystem::path& gt_dir,
                        const std::filesystem::path& pred_dir,
                        bool show_progress) {
    eval::OccupancyAccumulator total;
    for (const auto& frame : occupancy_per_frame(n, gt_dir, pred_dir, show_progress))
        merge_occupancy(frame, total);  // frame order: reproducible sum
    return occupancy_json(total);
}

// The assoc task: 2D mask tracks and their global ids against gt/masks (eval/association_metrics).
Json evaluate_association(const io::SequenceReader& sequence,
                          const std::filesystem::path& gt_dir,
                          const std::filesystem::path& pred_dir,
                          bool show_progress) {
    const core::SequenceInfo& info = sequence.info();
    const std::filesystem::path gt_masks = gt_dir / "masks";
    const std::filesystem::path pred_masks = pred_dir / "masks";
    const core::MaskTrackTable gt_table = io::read_mask_tracks(gt_masks / "tracks.json", info);
    const core::MaskTrackTable pred_table = io::read_mask_tracks(pred_masks / "tracks.json", info);
    std::vector<std::pair<std::uint32_t, core::ClassId>> classes;
    for (const auto& list : gt_table.cameras)
        for (const core::MaskTrack& t : list)
            classes.emplace_back(t.global_id != 0 ? t.global_id : t.id, t.class_id);
    std::sort(classes.begin(), classes.end());
    classes.erase(std::unique(classes.begin(), classes.end(),
                              [](const auto& a, const auto& b) { return a.first == b.first; }),
                  classes.end());
    const std::size_t n = sequence.frame_count();
    const std::size_t nc = info.cameras.size();
    std::vector<std::vector<eval::AssocFrameStats>> frames(nc,
                                                           std::vector<eval::AssocFrameStats>(n));
    ProgressBar progress("eval assoc", n, show_progress);
    for_frames(n, &progress, [&](std::size_t f) {
        for (std::size_t c = 0; c < nc; ++c) {
            const io::CameraMasks gt = io::read_camera_masks(gt_masks, info, c, f, &gt_table);
            const io::CameraMasks pred = io::read_camera_masks(pred_masks, info, c, f, &pred_table);
            frames[c][f] = eval::assoc_frame_stats(gt.instance, pred.instance);
        }
    });
    progress.finish();
    const eval::AssociationMetrics m = eval::association_metrics(frames, pred_table, classes);
    return {{"assoc",
             {{"object_purity", m.object_purity},
              {"id_purity", m.id_purity},
              {"mask_iou", m.mask_iou},
              {"recall", m.recall},
              {"small_recall", m.small_recall},
              {"class_confusion", m.class_confusion},
              {"class_accuracy", m.class_accuracy},
              {"objects", m.objects},
              {"global_ids", m.global_ids},
              {"tracks", m.tracks},
              {"instances", m.instances},
              {"small_instances", m.small_instances},
              {"confusable_tracks", m.confusable_tracks},
              {"id_switches", m.id_switches},
              {"long_tracks", m.long_tracks},
              {"long_tracks_switched", m.long_tracks_switched}}}};
}

// The document's head: its format, frame count and the conventions of every metric.
Json metrics_header(std::size_t frames) {
    return {
        {"format", kMetricsFormat},
        {"frames", frames},
        {"conventions",
         {{"det.iou",
           "Waymo: Hungarian on 3D IoU (vehicle 0.7, others 0.5), 101 score cut-offs, "
           "AP/APH with Waymo's interpolation (recall delta 0.05); L2 = all boxes with "
           "points, L1 = boxes with more than 5 points"},
          {"det.distance",
           "nuScenes: greedy by score, BEV centre distance < threshold, calc_ap "
           "(101 recall points, min_recall 0.1, min_precision 0.1), all boxes with points"},
          {"det.range", "3D centre distance in the vehicle frame"},
          {"track",
           "CLEAR MOT with Waymo's matching (continuity + Hungarian on 3D IoU) at the "
           "best-MOTA score cut-off; motp = mean IoU of matches; HOTA on 3D IoU"},
          {"seg", "per-point IoU over classes present; seg_camera: points some camera sees"},
          {"occ",
           "Occ3D: camera-mask voxels, one confusion matrix, mean over occupied classes "
           "present; flow_epe over moving occupied voxels (m/s)"}}}};
}

}  // namespace

Json evaluate_run(const EvalOptions& options) {
    for (const std::string& task : options.tasks) {
        if (!kEvalTasks.contains(task)) {
            throw std::invalid_argument("--tasks: unknown task '" + task +
                                        "' (tasks: det, track, seg, occ, assoc)");
        }
    }
    const io::SequenceReader sequence(options.gt_sequence);
    const std::filesystem::path gt_dir = options.gt_sequence / "gt";
    if (!std::filesystem::is_directory(gt_dir)) {
        throw io::InputError(gt_dir, "no ground truth: the sequence has no gt/ folder");
    }
    if (!std::filesystem::is_directory(options.pred_run)) {
        throw io::InputError(options.pred_run, "not a folder (expected a run folder)");
    }
    // A run made from another sequence would be scored against the wrong truth.
    check_run_matches_sequence(options.pred_run, options.gt_sequence);
    std::set<std::string> tasks = options.tasks;
    if (tasks.empty()) {
        if (std::filesystem::exists(gt_dir / "boxes.json")) tasks.insert({"det", "track"});
        if (std::filesystem::exists(gt_dir / "points")) tasks.insert("seg");
        if (std::filesystem::exists(gt_dir / "occupancy")) tasks.insert("occ");
        if (std::filesystem::exists(gt_dir / "masks" / "tracks.json") &&
            std::filesystem::exists(options.pred_run / "masks" / "tracks.json"))
            tasks.insert("assoc");
        if (tasks.empty())
            throw io::InputError(
                gt_dir, "no ground truth to evaluate (no boxes.json, points/, occupancy/)");
    }
    Json metrics = metrics_header(sequence.frame_count());
    const std::size_t n = sequence.frame_count();
    if (tasks.contains("det") || tasks.contains("track")) {
        const std::vector<core::Track> gt_tracks = io::read_boxes(gt_dir / "boxes.json", n);
        const std::vector<core::Track> pred_tracks =
            io::read_boxes(options.pred_run / "boxes.json", n);
        const bool det = tasks.contains("det");
        const bool track = tasks.contains("track");
        metrics.update(
            evaluate_boxes(gt_tracks, pred_tracks, n, det, track, options.waymo_strict, {}, ""));
        if (!sequence.info().cameras.empty()) {
            metrics.update(evaluate_boxes(gt_tracks, pred_tracks, n, det, track,
                                          options.waymo_strict, sequence.info().cameras,
                                          "_camera"));
        }
    }
    if (tasks.contains("seg"))
        metrics.update(evaluate_points(sequence, gt_dir, options.pred_run, options.show_progress));
    if (tasks.contains("occ"))
        metrics.update(evaluate_occupancy(n, gt_dir, options.pred_run, options.show_progress));
    if (tasks.contains("assoc")) {
        metrics["conventions"]["assoc"] =
            "tracks -> the gt object they overlap most; object_purity / id_purity over covered "
            "objects / global ids; mask_iou over instances matched at IoU >= 0.5; small = under "
            "32 px tall";
        metrics.update(
            evaluate_association(sequence, gt_dir, options.pred_run, options.show_progress));
    }
    return metrics;
}

std::string format_metrics_tables(const Json& metrics) {
    std::string out;
    char line[256];
    // Undefined values (null) print as NaN, which printf shows as "nan".
    auto pct = [](const Json& v) { return v.is_number() ? 100.0 * v.get<double>() : std::nan(""); };
    for (const char* det_key : {"det", "det_camera"}) {
        if (!metrics.contains(det_key)) continue;
        out += std::string(det_key) == "det"
                   ? "Detection (AP/APH in %, Waymo IoU criterion; distance AP nuScenes-style)\n"
                   : "Detection in the cameras' field of view (the paper's dagger setting)\n";
        std::snprintf(line, sizeof(line),
                      "  %-18s %7s %7s %7s %7s %7s | %6s %6s %6s %6s %6s | %7s\n", "group", "L1 AP",
                      "L1 APH", "L2 AP", "L2 APH", "recall", "d0.5", "d1", "d2", "d4", "mean",
                      "n_gt");
        out += line;
        for (const auto& [group, m] : metrics[det_key].items()) {
            const Json& d = m["distance"];
            std::snprintf(
                line, sizeof(line),
                "  %-18s %7.1f %7.1f %7.1f %7.1f %7.1f | %6.1f %6.1f %6.1f %6.1f %6.1f | %7s\n",
                group.c_str(), pct(m["iou"]["l1"]["ap"]), pct(m["iou"]["l1"]["aph"]),
                pct(m["iou"]["l2"]["ap"]), pct(m["iou"]["l2"]["aph"]),
                pct(m["iou"]["l2"]["recall"]), pct(d["0.5"]["ap"]), pct(d["1"]["ap"]),
                pct(d["2"]["ap"]), pct(d["4"]["ap"]), pct(d["mean"]["ap"]),
                m["num_gt"]["l2"].dump().c_str());
            out += line;
        }
    }
    for (const char* track_key : {"track", "track_camera"}) {
        if (!metrics.contains(track_key)) continue;
        out += std::string(track_key) == "track" ? "Tracking (%)\n"
                                                 : "Tracking in the cameras' field of view (%)\n";
        std::snprintf(line, sizeof(line), "  %-18s %7s %7s %7s %7s %7s\n", "group", "MOTA", "MOTP",
                      "HOTA", "IDsw", "motion");
        out += line;
        for (const auto& [group, m] : metrics[track_key].items()) {
            std::snprintf(line, sizeof(line), "  %-18s %7.1f %7.1f %7.1f %7s %7.1f\n",
                          group.c_str(), pct(m["mota"]), pct(m["motp"]), pct(m["hota"]),
                          m["id_switches"].dump().c_str(),
                          m.contains("motion_accuracy") ? pct(m["motion_accuracy"]) : std::nan(""));
            out += line;
        }
    }
    if (metrics.contains("assoc")) {
        const Json& m = metrics["assoc"];
        std::snprintf(line, sizeof(line),
                      "Association (%%): object purity %.1f, id purity %.1f over %s objects / %s "
                      "global ids\n  2D: mask IoU %.1f, recall %.1f, small recall %.1f, class "
                      "confusion %.1f, id switches %s (%s of %s long tracks)\n",
                      pct(m["object_purity"]), pct(m["id_purity"]), m["objects"].dump().c_str(),
                      m["global_ids"].dump().c_str(), pct(m["mask_iou"]), pct(m["recall"]),
                      pct(m["small_recall"]), pct(m["class_confusion"]),
                      m["id_switches"].dump().c_str(), m["long_tracks_switched"].dump().c_str(),
                      m["long_tracks"].dump().c_str());
        out += line;
    }
    for (const char* task : {"seg", "seg_camera", "occ"}) {
        if (!metrics.contains(task)) continue;
        const Json& m = metrics[task];
        std::snprintf(line, sizeof(line), "%s: mIoU %.1f%%", task, pct(m["miou"]));
        out += line;
        if (m.contains("flow_epe")) {
            std::snprintf(line, sizeof(line), ", flow EPE %.3f m/s over %s voxels",
                          m["flow_epe"].get<double>(), m["flow_voxels"].dump().c_str());
            out += line;
        }
        out += "\n ";
        for (const auto& [name, value] : m["iou"].items()) {
            std::snprintf(line, sizeof(line), " %s %.1f", name.c_str(), pct(value));
            out += line;
        }
        out += "\n";
    }
    return out;
}

namespace {

// Appends a sequence's tracks to the pooled ones: frames after the frames pooled so far, ids
// after the largest pooled id, so no box or track of two sequences can match or continue.
void pool_tracks(std::vector<core::Track> tracks,
                 std::size_t frame_offset,
                 std::vector<core::Track>& pooled) {
    std::uint32_t id_offset = 0;
    for (const core::Track& t : pooled)
        id_offset = std::max(id_offset, t.id);
    for (core::Track& t : tracks) {
        t.id += id_offset;
        for (core::TrackBox& box : t.boxes)
            box.frame += frame_offset;
        pooled.push_back(std::move(t));
    }
}

std::set<std::string> dataset_tasks(std::span<const SequenceEvalInput> sequences,
                                    const std::set<std::string>& asked) {
    for (const std::string& task : asked) {
        if (task == "assoc")
            throw std::invalid_argument("--tasks: assoc is scored per sequence (zopp eval --gt)");
        if (!kEvalTasks.contains(task))
            throw std::invalid_argument("--tasks: unknown task '" + task +
                                        "' (tasks: det, track, seg, occ)");
    }
    if (!asked.empty()) return asked;
    std::set<std::string> tasks{"det", "track", "seg", "occ"};
    for (const SequenceEvalInput& s : sequences) {
        const std::filesystem::path gt = s.gt_sequence / "gt";
        if (!std::filesystem::exists(gt / "boxes.json")) tasks.erase("det"), tasks.erase("track");
        if (!std::filesystem::exists(gt / "points")) tasks.erase("seg");
        if (!std::filesystem::exists(gt / "occupancy")) tasks.erase("occ");
    }
    if (tasks.empty())
        throw io::InputError(sequences.front().gt_sequence / "gt",
                             "no task has ground truth in every sequence (boxes.json, points/, "
                             "occupancy/)");
    return tasks;
}

// The pooled inputs of the box tasks: all boxes, and those in the cameras' field of view.
struct PooledBoxes {
    std::vector<core::Track> gt, pred, gt_camera, pred_camera;
    std::size_t frames = 0, camera_frames = 0;
    bool any_cameras = false;
};

}  // namespace

Json evaluate_dataset(std::span<const SequenceEvalInput> sequences, const EvalOptions& options) {
    if (sequences.empty()) throw std::invalid_argument("no sequences to evaluate");
    const std::set<std::string> tasks = dataset_tasks(sequences, options.tasks);
    const bool det = tasks.contains("det"), track = tasks.contains("track");
    PooledBoxes boxes;
    PointsTotals seg;
    eval::OccupancyAccumulator occ;
    std::size_t frames = 0;
    Json per_sequence = Json::object();
    for (const SequenceEvalInput& input : sequences) {
        const io::SequenceReader sequence(input.gt_sequence);
        const std::filesystem::path gt_dir = input.gt_sequence / "gt";
        if (!std::filesystem::is_directory(input.pred_run))
            throw io::InputError(input.pred_run, "not a folder (expected a run folder)");
        check_run_matches_sequence(input.pred_run, input.gt_sequence);
        const std::size_t n = sequence.frame_count();
        const auto& cameras = sequence.info().cameras;
        Json doc = {{"frames", n}};
        if (det || track) {
            std::vector<core::Track> gt = io::read_boxes(gt_dir / "boxes.json", n);
            std::vector<core::Track> pred = io::read_boxes(input.pred_run / "boxes.json", n);
            doc.update(evaluate_boxes(gt, pred, n, det, track, options.waymo_strict, {}, ""));
            if (!cameras.empty()) {
                doc.update(evaluate_boxes(gt, pred, n, det, track, options.waymo_strict, cameras,
                                          "_camera"));
                pool_tracks(eval::tracks_in_camera_fov(gt, cameras), boxes.camera_frames,
                            boxes.gt_camera);
                pool_tracks(eval::tracks_in_camera_fov(pred, cameras), boxes.camera_frames,
                            boxes.pred_camera);
                boxes.camera_frames += n;
                boxes.any_cameras = true;
            }
            pool_tracks(std::move(gt), frames, boxes.gt);
            pool_tracks(std::move(pred), frames, boxes.pred);
        }
        if (tasks.contains("seg")) {
            const PointsTotals part =
                accumulate_points(sequence, gt_dir, input.pred_run, options.show_progress);
            doc.update(points_json(part));
            seg.all.merge(part.all);
            seg.in_view.merge(part.in_view);
            seg.with_cameras = seg.with_cameras || part.with_cameras;
        }
        if (tasks.contains("occ")) {
            eval::OccupancyAccumulator part;
            for (const auto& frame :
                 occupancy_per_frame(n, gt_dir, input.pred_run, options.show_progress)) {
                merge_occupancy(frame, part);
                merge_occupancy(frame, occ);  // frame after frame, as over the joined sequence
            }
            doc.update(occupancy_json(part));
        }
        per_sequence[input.name] = doc;
        frames += n;
    }
    Json metrics = metrics_header(frames);
    metrics["conventions"]["pooling"] =
        "all sequences pooled before each metric: detections and tracks (frames and ids kept "
        "apart) into one AP/APH, MOTA and HOTA computation, points and voxels into one confusion "
        "matrix, as the Waymo, nuScenes and Occ3D tools do";
    if (det || track) {
        metrics.update(
            evaluate_boxes(boxes.gt, boxes.pred, frames, det, track, options.waymo_strict, {}, ""));
        if (boxes.any_cameras) {
            metrics.update(evaluate_boxes(boxes.gt_camera, boxes.pred_camera, boxes.camera_frames,
                                          det, track, options.waymo_strict, {}, "_camera"));
        }
    }
    if (tasks.contains("seg")) metrics.update(points_json(seg));
    if (tasks.contains("occ")) metrics.update(occupancy_json(occ));
    metrics["sequences"] = per_sequence;
    return metrics;
}

}  // namespace zopp::pipeline
