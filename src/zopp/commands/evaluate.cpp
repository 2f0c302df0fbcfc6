// SPDX-License-Identifier: MIT
// zopp eval on a sequence (evaluate_run) and pooled over a dataset (evaluate_dataset): picks the
// tasks that have ground truth and runs each (eval_tasks.hpp), into one zopp-metrics/1 document.
#include "zopp/commands/evaluate.hpp"

#include <algorithm>

#include "zopp/commands/eval_tasks.hpp"
#include "zopp/eval/camera_fov.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/run_record.hpp"

namespace zopp::commands {
namespace {

using namespace detail;  // the tasks
using pipeline::check_run_matches_sequence;

// The document's head: its format, frame count and the conventions of every metric.
Json metrics_header(std::size_t frames) {
    return {{"format", kMetricsFormat},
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

void check_task_names(const std::set<std::string>& tasks) {
    for (const std::string& task : tasks) {
        if (!kEvalTasks.contains(task)) {
            throw std::invalid_argument("--tasks: unknown task '" + task +
                                        "' (tasks: det, track, seg, occ, assoc)");
        }
    }
}

// The task names asked for, or those whose ground truth exists.
std::set<std::string> run_tasks(const EvalOptions& options, const std::filesystem::path& gt_dir) {
    std::set<std::string> tasks = options.tasks;
    if (!tasks.empty()) return tasks;
    if (std::filesystem::exists(gt_dir / "boxes.json")) tasks.insert({"det", "track"});
    if (std::filesystem::exists(gt_dir / "points")) tasks.insert("seg");
    if (std::filesystem::exists(gt_dir / "occupancy")) tasks.insert("occ");
    if (std::filesystem::exists(gt_dir / "masks" / "tracks.json") &&
        std::filesystem::exists(options.pred_run / "masks" / "tracks.json"))
        tasks.insert("assoc");
    if (tasks.empty())
        throw io::InputError(gt_dir,
                             "no ground truth to evaluate (no boxes.json, points/, occupancy/)");
    return tasks;
}

Json run_occupancy(std::size_t n,
                   const std::filesystem::path& gt_dir,
                   const std::filesystem::path& pred_dir,
                   bool show_progress) {
    eval::OccupancyAccumulator total;
    for (const auto& frame : occupancy_per_frame(n, gt_dir, pred_dir, show_progress))
        merge_occupancy(frame, total);  // frame order: reproducible sum
    return occupancy_json(total);
}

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

Json evaluate_run(const EvalOptions& options) {
    check_task_names(options.tasks);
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
    const std::set<std::string> tasks = run_tasks(options, gt_dir);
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
    if (tasks.contains("seg")) {
        metrics.update(points_json(
            accumulate_points(sequence, gt_dir, options.pred_run, options.show_progress)));
    }
    if (tasks.contains("occ"))
        metrics.update(run_occupancy(n, gt_dir, options.pred_run, options.show_progress));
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

}  // namespace zopp::commands
