// SPDX-License-Identifier: MIT
#include "zopp/render/image_convert.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace zopp::render {

cv::Mat image_to_bgr(const core::Image8& image) {
    const cv::Mat view(image.height_px, image.width_px, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                       const_cast<std::uint8_t*>(image.pixels.data()));
    cv::Mat out;
    cv::cvtColor(view, out, image.channels == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_GRAY2BGR);
    return out;
}

core::Image8 bgr_to_image(const cv::Mat& bgr_image) {
    cv::Mat rgb;
    cv::cvtColor(bgr_image, rgb, cv::COLOR_BGR2RGB);
    core::Image8 image;
    image.width_px = rgb.cols;
    image.height_px = rgb.rows;
    image.channels = 3;
    image.pixels.assign(rgb.data, rgb.data + rgb.total() * 3);
    return image;
}

core::Image8 side_by_side(const std::vector<core::Image8>& images) {
    int height = 0;
    for (const auto& image : images)
        height = std::max(height, image.height_px);
    std::vector<cv::Mat> mats;
    for (const auto& image : images) {
        cv::Mat m = image_to_bgr(image);
        cv::copyMakeBorder(m, m, 0, height - m.rows, 0, 4, cv::BORDER_CONSTANT,
                           cv::Scalar(0, 0, 0));
        mats.push_back(m);
    }
    cv::Mat out;
    cv::hconcat(mats, out);
    return bgr_to_image(out);
}

core::Image8 stacked(const std::vector<core::Image8>& images) {
    int width = 0;
    for (const auto& image : images)
        width = std::max(width, image.width_px);
    std::vector<cv::Mat> mats;
    for (const auto& image : images) {
        cv::Mat m = image_to_bgr(image);
        cv::copyMakeBorder(m, m, 0, 4, 0, width - m.cols, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
        mats.push_back(m);
    }
    cv::Mat out;
    cv::vconcat(mats, out);
    return bgr_to_image(out);
}

}  // namespace zopp::render
