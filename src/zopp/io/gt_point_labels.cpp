// SPDX-License-Identifier: MIT
#include "zopp/io/gt_point_labels.hpp"

namespace zopp::io {

void append_labels_from_boxes(const core::PointCloud& cloud,
                              const std::vector<LabelBox>& boxes,
                              std::vector<core::PointLabel>& labels) {
    std::vector<core::PointInBox> testers;
    testers.reserve(boxes.size());
    for (const LabelBox& b : boxes)
        testers.emplace_back(b.box);
    labels.reserve(labels.size() + cloud.size());
    for (std::size_t p = 0; p < cloud.size(); ++p) {
        core::PointLabel label;
        const Eigen::Vector3d point = cloud.xyz(p).cast<double>();
        for (std::size_t b = 0; b < testers.size(); ++b) {
            if (testers[b](point)) {
                label.class_id = static_cast<std::uint16_t>(boxes[b].class_id);
                label.instance_id = boxes[b].instance_id;
                break;
            }
        }
        labels.push_back(label);
    }
}

std::vector<LabelBox> label_boxes_of_frame(const std::vector<core::Track>& tracks,
                                           std::size_t frame) {
    std::vector<LabelBox> boxes;
    for (const core::Track& track : tracks) {
        for (const core::TrackBox& box : track.boxes) {
            if (box.frame == frame) boxes.push_back({box.box, track.class_id, track.id});
        }
    }
    return boxes;
}

void count_points_in_boxes(const std::vector<core::PointCloud>& clouds,
                           std::size_t frame,
                           std::vector<core::Track>& tracks) {
    for (core::Track& track : tracks) {
        for (core::TrackBox& box : track.boxes) {
            if (box.frame != frame) continue;
            const core::PointInBox inside(box.box);
            box.num_points = 0;
            for (const core::PointCloud& cloud : clouds) {
                for (std::size_t p = 0; p < cloud.size(); ++p)
                    box.num_points += inside(cloud.xyz(p).cast<double>()) ? 1U : 0U;
            }
        }
    }
}

}  // namespace zopp::io
