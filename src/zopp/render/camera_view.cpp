// SPDX-License-Identifier: MIT
#include "zopp/render/camera_view.hpp"

#include <algorithm>
#include <numeric>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "zopp/render/image_convert.hpp"

namespace zopp::render {
namespace {

constexpr double kNearPlane_m = 0.2;
constexpr int kSegmentSamples = 24;

void draw_mask_outlines(cv::Mat& canvas, const IdMask& mask) {
    for (int v = 0; v < mask.height_px; ++v) {
        for (int u = 0; u < mask.width_px; ++u) {
            const std::uint16_t id = mask.ids[static_cast<std::size_t>(v * mask.width_px + u)];
            if (id == 0) continue;
            const bool edge =
                u == 0 || v == 0 || u == mask.width_px - 1 || v == mask.height_px - 1 ||
                mask.ids[static_cast<std::size_t>(v * mask.width_px + u - 1)] != id ||
                mask.ids[static_cast<std::size_t>(v * mask.width_px + u + 1)] != id ||
                mask.ids[static_cast<std::size_t>((v - 1) * mask.width_px + u)] != id ||
                mask.ids[static_cast<std::size_t>((v + 1) * mask.width_px + u)] != id;
            if (!edge) continue;
            const Rgb c = instance_color(id);
            canvas.at<cv::Vec3b>(v, u) = cv::Vec3b(c[2], c[1], c[0]);
        }
    }
}

}  // namespace

std::vector<Eigen::Vector2d> project_segment(const core::CameraSensor& camera,
                                             const Eigen::Vector3d& a_vehicle,
                                             const Eigen::Vector3d& b_vehicle) {
    const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
    Eigen::Vector3d a = T_camera_vehicle * a_vehicle;
    Eigen::Vector3d b = T_camera_vehicle * b_vehicle;
    if (a.z() < kNearPlane_m && b.z() < kNearPlane_m) return {};
    // Clip to the near plane so the part behind the camera is not drawn wrapped around.
    if (a.z() < kNearPlane_m) a = a + (kNearPlane_m - a.z()) / (b.z() - a.z()) * (b - a);
    if (b.z() < kNearPlane_m) b = b + (kNearPlane_m - b.z()) / (a.z() - b.z()) * (a - b);
    std::vector<Eigen::Vector2d> pixels;
    for (int i = 0; i <= kSegmentSamples; ++i) {
        const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / kSegmentSamples);
        if (const auto pixel = camera.model.project(p, kNearPlane_m * 0.5))
            pixels.push_back(*pixel);
    }
    return pixels;
}

core::Image8 draw_camera_view(const core::Image8& image,
                              const core::CameraSensor& camera,
                              const CameraOverlay& overlay) {
    cv::Mat canvas = image_to_bgr(image);
    if (overlay.mask != nullptr && overlay.mask->width_px == image.width_px &&
        overlay.mask->height_px == image.height_px) {
        draw_mask_outlines(canvas, *overlay.mask);
    }
    // Points far to near, so near points are drawn on top.
    const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
    struct Projected {
        cv::Point pixel;
        double depth_m;
        Rgb color;
    };
    std::vector<Projected> projected;
    for (const ColoredPoint& point : overlay.points) {
        const Eigen::Vector3d p_camera = T_camera_vehicle * point.p_vehicle;
        const auto pixel = camera.model.project(p_camera);
        if (!pixel || !camera.model.in_image(*pixel)) continue;
        projected.push_back({cv::Point(static_cast<int>(std::lround(pixel->x())),
                                       static_cast<int>(std::lround(pixel->y()))),
                             p_camera.z(), point.color});
    }
    std::sort(projected.begin(), projected.end(),
              [](const Projected& a, const Projected& b) { return a.depth_m > b.depth_m; });
    for (const Projected& p : projected) {
        cv::circle(canvas, p.pixel, overlay.point_radius_px, bgr(p.color), cv::FILLED, cv::LINE_8);
    }
    // Boxes: the 12 edges, plus a line from the centre of the front face to its top, so the
    // heading reads at a glance.
    constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                   {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (const LabeledBox& labeled : overlay.boxes) {
        const auto corners = core::box_corners(labeled.box);
        for (const auto& edge : kEdges) {
            const auto line = project_segment(camera, corners[static_cast<std::size_t>(edge[0])],
                                              corners[static_cast<std::size_t>(edge[1])]);
            for (std::size_t i = 1; i < line.size(); ++i) {
                cv::line(canvas, cv::Point2d(line[i - 1].x(), line[i - 1].y()),
                         cv::Point2d(line[i].x(), line[i].y()), bgr(labeled.color), 1, cv::LINE_AA);
            }
        }
        const Eigen::Vector3d front_bottom = 0.5 * (corners[0] + corners[3]);
        const Eigen::Vector3d front_top = 0.5 * (corners[4] + corners[7]);
        const auto cross = project_segment(camera, front_bottom, front_top);
        for (std::size_t i = 1; i < cross.size(); ++i) {
            cv::line(canvas, cv::Point2d(cross[i - 1].x(), cross[i - 1].y()),
                     cv::Point2d(cross[i].x(), cross[i].y()), bgr(labeled.color), 2, cv::LINE_AA);
        }
        if (!labeled.label.empty()) {
            const auto top = project_segment(camera, corners[4], corners[4]);
            if (!top.empty() && camera.model.in_image(top.front())) {
                cv::putText(canvas, labeled.label,
                            cv::Point2d(top.front().x(), top.front().y() - 3),
                            cv::FONT_HERSHEY_SIMPLEX, 0.35, bgr(labeled.color), 1, cv::LINE_AA);
            }
        }
    }
    return bgr_to_image(canvas);
}

}  // namespace zopp::render
