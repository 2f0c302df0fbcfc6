// SPDX-License-Identifier: MIT
#include "zopp/render/bev_view.hpp"

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "zopp/render/image_convert.hpp"

namespace zopp::render {

Eigen::Vector2d bev_pixel(const Eigen::Vector2d& xy_vehicle, const BevConfig& config) {
    const double half = config.range_m * config.pixels_per_m;
    return {half - xy_vehicle.y() * config.pixels_per_m,
            half - xy_vehicle.x() * config.pixels_per_m};
}

core::Image8 draw_bev(const BevOverlay& overlay, const BevConfig& config) {
    const int size = static_cast<int>(std::lround(2.0 * config.range_m * config.pixels_per_m));
    cv::Mat canvas(size, size, CV_8UC3, cv::Scalar(20, 20, 20));
    auto px = [&](const Eigen::Vector2d& xy) {
        const Eigen::Vector2d p = bev_pixel(xy, config);
        return cv::Point2d(p.x(), p.y());
    };
    // Range rings every 10 m.
    for (double r = 10.0; r <= config.range_m; r += 10.0) {
        cv::circle(canvas, px({0, 0}), static_cast<int>(r * config.pixels_per_m),
                   cv::Scalar(50, 50, 50), 1, cv::LINE_AA);
    }
    for (const ColoredPoint& point : overlay.points) {
        const cv::Point2d p = px(point.p_vehicle.head<2>().cast<double>());
        if (p.x < 0 || p.y < 0 || p.x >= size || p.y >= size) continue;
        canvas.at<cv::Vec3b>(static_cast<int>(p.y), static_cast<int>(p.x)) =
            cv::Vec3b(point.color[2], point.color[1], point.color[0]);
    }
    for (const Trail& trail : overlay.trails) {
        for (std::size_t i = 1; i < trail.xy_vehicle.size(); ++i) {
            cv::line(canvas, px(trail.xy_vehicle[i - 1]), px(trail.xy_vehicle[i]), bgr(trail.color),
                     1, cv::LINE_AA);
        }
    }
    for (const LabeledBox& labeled : overlay.boxes) {
        const auto corners = core::box_corners(labeled.box);
        for (std::size_t i = 0; i < 4; ++i) {
            cv::line(canvas, px(corners[i].head<2>()), px(corners[(i + 1) % 4].head<2>()),
                     bgr(labeled.color), 1, cv::LINE_AA);
        }
        // Heading: from the centre to the middle of the front edge.
        const Eigen::Vector2d front = 0.5 * (corners[0].head<2>() + corners[3].head<2>());
        cv::line(canvas, px(labeled.box.center.head<2>()), px(front), bgr(labeled.color), 1,
                 cv::LINE_AA);
        if (!labeled.label.empty()) {
            cv::putText(canvas, labeled.label, px(corners[1].head<2>()), cv::FONT_HERSHEY_SIMPLEX,
                        0.35, bgr(labeled.color), 1, cv::LINE_AA);
        }
    }
    // The ego vehicle: a 4.8 x 2.1 m outline at the origin (rear axle), facing up.
    const core::Box3 ego{{1.4, 0.0, 0.0}, {4.8, 2.1, 1.6}, 0.0};
    const auto ego_corners = core::box_corners(ego);
    for (std::size_t i = 0; i < 4; ++i) {
        cv::line(canvas, px(ego_corners[i].head<2>()), px(ego_corners[(i + 1) % 4].head<2>()),
                 cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    if (!overlay.title.empty()) {
        cv::putText(canvas, overlay.title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                    cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
    }
    return bgr_to_image(canvas);
}

}  // namespace zopp::render
