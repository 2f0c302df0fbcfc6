// SPDX-License-Identifier: MIT
#include "zopp/eval/box_errors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace zopp::eval {

std::vector<BoxError> matched_box_errors(const std::vector<FrameBoxes>& frames,
                                         const BoxErrorConfig& config) {
    std::vector<BoxError> errors;
    for (const FrameBoxes& frame : frames) {
        std::vector<std::size_t> order(frame.pred.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return frame.pred[a].score > frame.pred[b].score;
        });
        std::vector<char> taken(frame.gt.size(), 0);
        for (const std::size_t p : order) {
            const core::Box3& pred = frame.pred[p].box;
            std::size_t best = frame.gt.size();
            double best_m = config.match_distance_m;
            for (std::size_t g = 0; g < frame.gt.size(); ++g) {
                if (taken[g]) continue;
                const double d_m = (frame.gt[g].box.center - pred.center).head<2>().norm();
                if (d_m < best_m) best = g, best_m = d_m;
            }
            if (best == frame.gt.size()) continue;
            taken[best] = 1;
            const core::Box3& gt = frame.gt[best].box;
            double yaw =
                std::abs(std::remainder(pred.heading_rad - gt.heading_rad, 2.0 * std::numbers::pi));
            errors.push_back({best_m, pred.size.x() - gt.size.x(), pred.size.y() - gt.size.y(),
                              pred.size.z() - gt.size.z(), std::min(yaw, std::numbers::pi)});
        }
    }
    return errors;
}

Histogram histogram(const std::vector<double>& values,
                    double start,
                    double width,
                    std::size_t bins) {
    Histogram h{start, width, std::vector<std::size_t>(bins, 0), 0, 0};
    for (const double v : values) {
        const double slot = std::floor((v - start) / width);
        if (slot < 0.0)
            ++h.below;
        else if (slot >= static_cast<double>(bins))
            ++h.above;
        else
            ++h.counts[static_cast<std::size_t>(slot)];
    }
    return h;
}

double median(std::vector<double> values) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace zopp::eval
