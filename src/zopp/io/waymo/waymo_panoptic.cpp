// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_panoptic.hpp"

#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "zopp/core/labels.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/waymo/waymo_convert.hpp"

namespace zopp::io::waymo::detail {

void write_panoptic(const RecordContext& where,
                    const std::filesystem::path& out,
                    const std::string& camera,
                    const core::CameraSensor& sensor,
                    std::size_t frame_index,
                    const wire::PanopticLabel& label,
                    MaskTrackClasses& mask_tracks) {
    const std::string field = "images[" + camera + "].camera_segmentation_label";
    const std::string& png = label.panoptic_label();
    // The size from the header first: a label of another size is refused before the decoder
    // allocates whatever its header claims (2^30 pixels in a few hundred bytes).
    ImageSize header;
    try {
        header =
            read_image_size(field, {reinterpret_cast<const std::uint8_t*>(png.data()), png.size()});
    } catch (const InputError&) {
        where.fail(field + ".panoptic_label: not a 16-bit single-channel PNG");
    }
    if (header.width_px != sensor.model.width_px() ||
        header.height_px != sensor.model.height_px()) {
        where.fail(field + ".panoptic_label: " + std::to_string(header.width_px) + "x" +
                   std::to_string(header.height_px) + ", the camera is " +
                   std::to_string(sensor.model.width_px()) + "x" +
                   std::to_string(sensor.model.height_px()));
    }
    cv::Mat decoded;
    try {
        decoded = cv::imdecode(cv::_InputArray(reinterpret_cast<const std::uint8_t*>(png.data()),
                                               static_cast<int>(png.size())),
                               cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
        decoded = cv::Mat();
    }
    if (decoded.empty() || decoded.type() != CV_16UC1) {
        where.fail(field + ".panoptic_label: not a 16-bit single-channel PNG");
    }
    if (decoded.cols != sensor.model.width_px() || decoded.rows != sensor.model.height_px()) {
        where.fail(field + ".panoptic_label: " + std::to_string(decoded.cols) + "x" +
                   std::to_string(decoded.rows) + ", the camera is " +
                   std::to_string(sensor.model.width_px()) + "x" +
                   std::to_string(sensor.model.height_px()));
    }
    const int divisor = label.panoptic_label_divisor();
    if (divisor <= 0) where.fail(field + ".panoptic_label_divisor: must be positive");
    std::unordered_map<int, int> global_of_local;
    for (const auto& mapping : label.instance_id_to_global_id_mapping()) {
        global_of_local[mapping.local_instance_id()] = mapping.global_instance_id();
    }
    Image16 instances{decoded.cols, decoded.rows, {}};
    instances.pixels.resize(static_cast<std::size_t>(decoded.cols) *
                            static_cast<std::size_t>(decoded.rows));
    core::Image8 semantic{decoded.cols, decoded.rows, 1, {}};
    semantic.pixels.resize(instances.pixels.size());
    auto& tracks = mask_tracks[camera];
    std::size_t i = 0;
    for (int r = 0; r < decoded.rows; ++r) {
        const auto* row = decoded.ptr<std::uint16_t>(r);
        for (int c = 0; c < decoded.cols; ++c, ++i) {
            const int value = row[c];
            const core::ClassId class_id = class_of_camera_segmentation(value / divisor);
            semantic.pixels[i] = static_cast<std::uint8_t>(class_id);
            const int local = value % divisor;
            if (local == 0 || !core::is_thing(class_id)) continue;
            const auto global = global_of_local.find(local);
            // Without a mapping the local id is only unique within this image; skipping it keeps
            // every id in masks/ a cross-camera, cross-frame id.
            if (global == global_of_local.end() || global->second <= 0) continue;
            if (global->second > 65535) where.fail(field + ": global instance id above 65535");
            const auto id = static_cast<std::uint16_t>(global->second);
            instances.pixels[i] = id;
            tracks.emplace(id, class_id);
        }
    }
    write_png16(instance_mask_path(out / "gt" / "masks", camera, frame_index), instances);
    write_image8(semantic_mask_path(out / "gt" / "masks", camera, frame_index), semantic);
}

core::MaskTrackTable mask_track_table(const core::SequenceInfo& info,
                                      const MaskTrackClasses& tracks) {
    core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        const auto found = tracks.find(info.cameras[c].name);
        if (found == tracks.end()) continue;
        for (const auto& [id, class_id] : found->second) {
            core::MaskTrack track;
            track.id = static_cast<std::uint16_t>(id);  // checked <= 65535 where it was read
            track.class_id = class_id;
            track.prompt = std::string(core::class_name(class_id));
            track.global_id = id;
            table.cameras[c].push_back(std::move(track));
        }
    }
    return table;
}

}  // namespace zopp::io::waymo::detail
