// SPDX-License-Identifier: MIT
#include "zopp/eval/occupancy_metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace zopp::eval {

void accumulate_occupancy(const core::OccupancyGrid& gt,
                          const core::OccupancyGrid& pred,
                          OccupancyAccumulator& accumulator) {
    if (gt.dims != pred.dims) throw std::invalid_argument("occupancy grids differ in size");
    const std::size_t n = gt.num_voxels();
    for (std::size_t i = 0; i < n; ++i) {
        if (!gt.mask_camera[i]) continue;
        const std::uint8_t g = gt.semantics[i];
        if (g == core::kOccUnknownClass) continue;
        const std::uint8_t p = pred.semantics[i];
        if (p == core::kOccUnknownClass) {
            // Occupied but unnamed: not free and not any class, so a miss for the true class.
            ++accumulator.unknown_misses[g];
        } else {
            accumulator.confusion.add(g, p);
        }
        if (g != core::kOccFree) {
            const float gx = gt.flow[2 * i];
            const float gy = gt.flow[2 * i + 1];
            if (gx != 0.0F || gy != 0.0F) {
                accumulator.flow_error_sum +=
                    std::hypot(static_cast<double>(pred.flow[2 * i] - gx),
                               static_cast<double>(pred.flow[2 * i + 1] - gy));
                ++accumulator.flow_voxels;
            }
        }
    }
}

OccupancyMetrics occupancy_metrics(const OccupancyAccumulator& accumulator) {
    OccupancyMetrics metrics;
    const auto& counts = accumulator.confusion.counts;
    double sum = 0.0;
    int present = 0;
    for (std::size_t c = 0; c < core::kNumClasses; ++c) {
        std::uint64_t row = accumulator.unknown_misses[c];
        std::uint64_t col = 0;
        for (std::size_t k = 0; k < core::kNumClasses; ++k) {
            row += counts[c][k];
            col += counts[k][c];
        }
        const std::uint64_t tp = counts[c][c];
        const std::uint64_t uni = row + col - tp;
        if (uni == 0) continue;
        metrics.per_class[c] = {true, static_cast<double>(tp) / static_cast<double>(uni)};
        if (c == core::kOccFree) continue;  // Occ3D averages the occupied classes only
        sum += metrics.per_class[c].iou;
        ++present;
    }
    metrics.miou = present > 0 ? sum / present : 0.0;
    metrics.flow_voxels = accumulator.flow_voxels;
    metrics.flow_epe =
        accumulator.flow_voxels > 0
            ? accumulator.flow_error_sum / static_cast<double>(accumulator.flow_voxels)
            : 0.0;
    return metrics;
}

}  // namespace zopp::eval
