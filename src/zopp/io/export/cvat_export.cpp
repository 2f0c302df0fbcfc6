// SPDX-License-Identifier: MIT
// CVAT's "Kitti Raw Format 1.0": tracklet_labels.xml (KITTI raw tracklets, a boost
// serialization archive) plus velodyne_points/data/NNNNNNNNNN.bin, both in KITTI's Velodyne
// frame (zopp's vehicle frame raised 1.73 m). A tracklet is one zopp track, in track id order;
// its pose per frame is the bottom centre (tx, ty, tz) and yaw rz; its size (h, w, l) is the
// track's median. Frames a track skips are filled by linear interpolation (state 1,
// "interpolated"); zopp's boxes have state 2 ("labeled").
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "zopp/core/angle.hpp"
#include "zopp/io/export/export_file.hpp"
#include "zopp/io/export/export_util.hpp"
#include "zopp/io/export/kitti_camera.hpp"
#include "zopp/io/export/writers.hpp"

namespace zopp::io::exports {
namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string pose_xml(const Eigen::Vector3d& bottom, double yaw, int state) {
    return format_text(
        "      <item class_id=\"3\" tracking_level=\"0\" version=\"2\">\n"
        "        <tx>%.6f</tx><ty>%.6f</ty><tz>%.6f</tz><rx>0</rx><ry>0</ry><rz>%.6f</rz>\n"
        "        <state>%d</state><occlusion>-1</occlusion><occlusion_kf>-1</occlusion_kf>"
        "<truncation>-1</truncation><amt_occlusion>-1</amt_occlusion>"
        "<amt_occlusion_kf>-1</amt_occlusion_kf><amt_border_l>-1</amt_border_l>"
        "<amt_border_r>-1</amt_border_r><amt_border_kf>-1</amt_border_kf>\n"
        "      </item>\n",
        bottom.x(), bottom.y(), bottom.z(), yaw, state);
}

std::string tracklet_xml(const std::vector<ExportBox>& boxes) {
    const core::SE3 T = T_velo_vehicle();
    std::vector<double> l, w, h;
    for (const ExportBox& b : boxes) {
        l.push_back(b.box.size.x()), w.push_back(b.box.size.y()), h.push_back(b.box.size.z());
    }
    const double height = median(h);
    std::string poses;
    std::size_t count = 0;
    const auto bottom = [&](const ExportBox& b) {
        const Eigen::Vector3d p = b.box.center - Eigen::Vector3d(0, 0, b.box.size.z() / 2);
        return Eigen::Vector3d(T * p);
    };
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        poses += pose_xml(bottom(boxes[i]), boxes[i].box.heading_rad, 2);
        ++count;
        if (i + 1 == boxes.size()) break;
        const std::size_t gap = boxes[i + 1].frame - boxes[i].frame;
        for (std::size_t k = 1; k < gap; ++k, ++count) {
            const double t = static_cast<double>(k) / static_cast<double>(gap);
            const double dyaw =
                core::wrap_angle_rad(boxes[i + 1].box.heading_rad - boxes[i].box.heading_rad);
            poses += pose_xml((1 - t) * bottom(boxes[i]) + t * bottom(boxes[i + 1]),
                              core::wrap_angle_rad(boxes[i].box.heading_rad + t * dyaw), 1);
        }
    }
    return format_text(
               "  <item class_id=\"1\" tracking_level=\"0\" version=\"1\">\n"
               "    <objectType>%s</objectType>\n"
               "    <h>%.6f</h><w>%.6f</w><l>%.6f</l>\n"
               "    <first_frame>%zu</first_frame>\n"
               "    <poses class_id=\"2\" tracking_level=\"0\" version=\"0\">\n"
               "      <count>%zu</count><item_version>2</item_version>\n",
               kitti_type(boxes.front().class_id).c_str(), height, median(w), median(l),
               boxes.front().frame, count) +
           poses + "    </poses>\n    <finished>1</finished>\n  </item>\n";
}

}  // namespace

void write_cvat(const ExportRun& run,
                const ExportOptions&,
                const Out& out,
                const ExportProgress& progress) {
    std::map<std::uint32_t, std::vector<ExportBox>> tracks;  // by id, boxes in frame order
    for (const std::vector<ExportBox>& frame : run.frames)
        for (const ExportBox& b : frame)
            tracks[b.track_id].push_back(b);
    std::string xml =
        "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\" ?>\n"
        "<!DOCTYPE boost_serialization>\n"
        "<boost_serialization signature=\"serialization::archive\" version=\"9\">\n"
        "<tracklets class_id=\"0\" tracking_level=\"0\" version=\"0\">\n" +
        format_text("  <count>%zu</count>\n  <item_version>1</item_version>\n", tracks.size());
    for (const auto& [id, boxes] : tracks)
        xml += tracklet_xml(boxes);
    xml += "</tracklets>\n</boost_serialization>\n";
    write_export_text(out / "tracklet_labels.xml", xml);
    for_each_frame(run.info.frame_count, progress, [&](std::size_t f) {
        write_velodyne_scan(run, f,
                            out / "velodyne_points" / "data" / format_text("%010zu.bin", f));
    });
}

}  // namespace zopp::io::exports
