// SPDX-License-Identifier: MIT
// OpenPCDet's custom dataset layout (also read by mmdetection3d's custom dataset, whose point
// loader takes .npy): points/NNNNNN.npy float32 (N, 4) x, y, z, intensity; labels/NNNNNN.txt
// "x y z dx dy dz heading_angle category_name" (centre, length, width, height, yaw CCW from +x);
// ImageSets/train.txt and val.txt. Everything in zopp's vehicle frame (docs/conventions.md:
// x forward, y left, z up).
#include <algorithm>
#include <string>

#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/writers.hpp"
#include "zopp/io/npy.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::io::exports {

void write_openpcdet(const ExportRun& run,
                     const ExportOptions&,
                     const Out& out,
                     const ExportProgress& progress) {
    // Contiguous split: the last tenth of the frames for validation (at least one frame when
    // there are two or more), so neighbouring, near-identical frames do not straddle the split.
    const std::size_t n = run.info.frame_count;
    const std::size_t val = n >= 2 ? std::max<std::size_t>(1, n / 10) : 0;
    std::string train_ids, val_ids;
    for (std::size_t f = 0; f < n; ++f)
        (f < n - val ? train_ids : val_ids) += frame_stem(f) + "\n";
    write_export_text(out / "ImageSets" / "train.txt", train_ids);
    write_export_text(out / "ImageSets" / "val.txt", val_ids);
    for_each_frame(n, progress, [&](std::size_t f) {
        std::string labels;
        for (const ExportBox& b : run.frames[f]) {
            labels += format_text("%.6f %.6f %.6f %.6f %.6f %.6f %.6f ", b.box.center.x(),
                                  b.box.center.y(), b.box.center.z(), b.box.size.x(),
                                  b.box.size.y(), b.box.size.z(), b.box.heading_rad) +
                      std::string(core::class_name(b.class_id)) + "\n";
        }
        write_export_text(out / "labels" / (frame_stem(f) + ".txt"), labels);
        const core::PointCloud cloud = run.read_points(f);
        const NpyArray header{"<f4", {cloud.size(), 4}, {}};
        const std::string preamble = npy_preamble(header);
        std::vector<std::uint8_t> bytes(preamble.begin(), preamble.end());
        const auto* data = reinterpret_cast<const std::uint8_t*>(cloud.points.data());
        bytes.insert(bytes.end(), data, data + cloud.size() * sizeof(core::PointXYZI));
        write_export_file(out / "points" / (frame_stem(f) + ".npy"), bytes);
    });
}

}  // namespace zopp::io::exports
