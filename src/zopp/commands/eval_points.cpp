// SPDX-License-Identifier: MIT
// The seg task: per-point labels against gt/points, over all points and the cameras' view.
#include <filesystem>

#include "zopp/commands/eval_tasks.hpp"
#include "zopp/eval/segmentation.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/lidar_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::commands::detail {
namespace {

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

}  // namespace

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

}  // namespace zopp::commands::detail
