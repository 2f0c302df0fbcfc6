// SPDX-License-Identifier: MIT
// The occ task: occupancy grids against gt/occupancy (Occ3D mIoU and flow EPE).
#include "zopp/commands/eval_tasks.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::commands::detail {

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

}  // namespace zopp::commands::detail
