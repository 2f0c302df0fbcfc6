// SPDX-License-Identifier: MIT
#include "zopp/render/occupancy_view.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "zopp/render/image_convert.hpp"
#include "zopp/render/palette.hpp"

namespace zopp::render {

core::Image8 draw_occupancy_top_down(const core::OccupancyGrid& grid, int pixels_per_voxel) {
    const int nx = static_cast<int>(grid.dims[0]);
    const int ny = static_cast<int>(grid.dims[1]);
    // Same orientation as the BEV: +x up, +y left.
    cv::Mat small(nx, ny, CV_8UC3, cv::Scalar(15, 15, 15));
    for (std::size_t ix = 0; ix < grid.dims[0]; ++ix) {
        for (std::size_t iy = 0; iy < grid.dims[1]; ++iy) {
            bool visible = false;
            bool moving = false;
            std::uint8_t top = core::kOccFree;
            for (std::size_t iz = 0; iz < grid.dims[2]; ++iz) {
                const std::size_t i = grid.index(ix, iy, iz);
                visible = visible || grid.mask_camera[i] != 0;
                if (grid.semantics[i] != core::kOccFree) {
                    top = grid.semantics[i];
                    moving = moving || grid.flow[2 * i] != 0.0F || grid.flow[2 * i + 1] != 0.0F;
                }
            }
            if (top == core::kOccFree) continue;
            Rgb c = top == core::kOccUnknownClass ? Rgb{255, 255, 255}
                                                  : class_color(static_cast<core::ClassId>(top));
            if (!visible)
                c = {static_cast<std::uint8_t>(c[0] / 3), static_cast<std::uint8_t>(c[1] / 3),
                     static_cast<std::uint8_t>(c[2] / 3)};
            if (moving) c = {255, 255, 255};
            small.at<cv::Vec3b>(nx - 1 - static_cast<int>(ix), ny - 1 - static_cast<int>(iy)) =
                cv::Vec3b(c[2], c[1], c[0]);
        }
    }
    cv::Mat big;
    cv::resize(small, big, cv::Size(), pixels_per_voxel, pixels_per_voxel, cv::INTER_NEAREST);
    return bgr_to_image(big);
}

}  // namespace zopp::render
