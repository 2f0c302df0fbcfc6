// SPDX-License-Identifier: MIT
// The assoc task: 2D mask tracks and their global ids against gt/masks.
#include <algorithm>

#include "zopp/commands/eval_tasks.hpp"
#include "zopp/eval/association_metrics.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::commands::detail {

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

}  // namespace zopp::commands::detail
