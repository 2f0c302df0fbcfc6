// SPDX-License-Identifier: MIT
// vision.backend=oracle: an emulated SAM-Track run from the sequence's gt/masks.
#include <set>

#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/stages/vision_stage_detail.hpp"

namespace zopp::pipeline::vision_detail {

void write_frame_masks(const std::filesystem::path& masks_dir,
                       const core::CameraSensor& camera,
                       std::size_t frame,
                       const core::Image16& instance,
                       const core::Image8& semantic) {
    io::write_png16(io::instance_mask_path(masks_dir, camera.name, frame), instance);
    if (!semantic.empty()) {
        io::write_image8(io::semantic_mask_path(masks_dir, camera.name, frame), semantic);
    }
}

// The oracle: an emulated SAM-Track run from gt/masks (paper 3.1.1; docs/vision.md).
void run_oracle(StageContext& context,
                const vision::OracleConfig& oracle,
                const std::filesystem::path& masks_out) {
    const core::SequenceInfo& info = context.sequence.info();
    const std::filesystem::path gt_masks = context.sequence.path() / "gt" / "masks";
    const core::MaskTrackTable gt_table = io::read_mask_tracks(gt_masks / "tracks.json", info);
    const std::size_t n = info.frame_count;
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    ProgressBar progress("vision", n * info.cameras.size(), context.show_progress);
    double id_switches = 0;
    double confused = 0;
    // The truth's ids are global ids (one id space); the class is per object.
    std::set<std::pair<std::uint32_t, core::ClassId>> classes;
    for (const auto& list : gt_table.cameras)
        for (const core::MaskTrack& t : list)
            classes.insert({t.global_id != 0 ? t.global_id : t.id, t.class_id});
    // Per camera two passes over the truth's masks (vision::CameraOracle): what each frame
    // shows, the tracker, then each frame's masks, read again: memory is objects, not pixels.
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        for (const core::MaskTrack& t : gt_table.cameras[c])
            if (t.global_id != t.id && t.global_id != 0)
                throw io::InputError(gt_masks / "tracks.json",
                                     "ground-truth masks must use global ids as pixel values");
        vision::CameraOracle camera(oracle, c, n, {classes.begin(), classes.end()});
        for_frames_writing(n, nullptr, [&](std::size_t f) {
            camera.observe(f, io::read_camera_masks(gt_masks, info, c, f, &gt_table).instance);
        });
        camera.track();
        for_frames_writing(n, &progress, [&](std::size_t f) {
            const io::CameraMasks masks = io::read_camera_masks(gt_masks, info, c, f, &gt_table);
            core::Image16 instance;
            core::Image8 semantic;
            camera.render(f, masks.instance, &masks.semantic, instance, semantic);
            write_frame_masks(masks_out, info.cameras[c], f, instance, semantic);
        });
        vision::CameraOracle::Table result = camera.table();
        id_switches += static_cast<double>(result.id_switches);
        confused += static_cast<double>(result.confused_tracks);
        table.cameras[c] = std::move(result.tracks);
    }
    progress.finish();
    context.counts["oracle_id_switches"] = id_switches;
    context.counts["oracle_confused_tracks"] = confused;
    io::write_mask_tracks(masks_out / "vision_tracks.json", info, table);
}

}  // namespace zopp::pipeline::vision_detail
