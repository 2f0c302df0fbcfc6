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
    const std::uint8_t* mask = gt.mask_camera.data();
    const std::uint8_t* g_sem = gt.semantics.data();
    const std::uint8_t* p_sem = pred.semantics.data();
    const float* g_flow = gt.flow.data();
    const float* p_flow = pred.flow.data();
    // A local table indexed [gt][pred] with pred 255 folded into an extra column; merged once.
    std::array<std::array<std::uint64_t, core::kNumClasses + 1>, 256> table{};
    for (std::size_t i = 0; i < n; ++i) {
        if (!mask[i]) continue;
        const std::uint8_t g = g_sem[i];
        const std::uint8_t p = p_sem[i];
        ++table[g][p >= core::kNumClasses ? core::kNumClasses : p];  // 255 (or invalid): unnamed
        if (g != core::kOccFree && g != core::kOccUnknownClass &&
            (g_flow[2 * i] != 0.0F || g_flow[2 * i + 1] != 0.0F)) {
            accumulator.flow_error_sum +=
                std::hypot(static_cast<double>(p_flow[2 * i] - g_flow[2 * i]),
                           static_cast<double>(p_flow[2 * i + 1] - g_flow[2 * i + 1]));
            ++accumulator.flow_voxels;
        }
    }
    for (std::size_t g = 0; g < core::kNumClasses; ++g) {  // ground truth 255 is not scored
        for (std::size_t p = 0; p < core::kNumClasses; ++p)
            accumulator.confusion.counts[g][p] += table[g][p];
        // Occupied but unnamed: not free and not any class, so a miss for the true class.
        if (g != core::kOccFree) accumulator.unknown_misses[g] += table[g][core::kNumClasses];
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
