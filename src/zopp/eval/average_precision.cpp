// SPDX-License-Identifier: MIT
#include "zopp/eval/average_precision.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace zopp::eval {

double waymo_average_precision(const std::vector<double>& precisions,
                               const std::vector<double>& recalls,
                               double recall_delta) {
    if (precisions.size() != recalls.size()) {
        throw std::invalid_argument("precisions and recalls differ in length");
    }
    // Step 1: recall -> best precision at that recall, with the recall-0 point present.
    std::map<double, double> best;
    best[0.0] = 1.0;
    for (std::size_t i = 0; i < recalls.size(); ++i) {
        auto [it, inserted] = best.emplace(recalls[i], precisions[i]);
        if (!inserted) it->second = std::max(it->second, precisions[i]);
    }
    // Step 2: sweep from high recall to low with the running maximum precision, filling gaps
    // wider than the delta with points at the envelope of the higher side.
    std::vector<std::pair<double, double>> curve;  // (recall, precision), descending recall
    double envelope = 0.0;
    for (auto it = best.rbegin(); it != best.rend(); ++it) {
        const double recall = it->first;
        if (!curve.empty()) {
            double upper = curve.back().first;
            while (upper - recall > recall_delta + 1e-6) {
                upper -= recall_delta;
                curve.emplace_back(upper, envelope);
            }
        }
        envelope = std::max(envelope, it->second);
        curve.emplace_back(recall, envelope);
    }
    // Step 3: the recall-0 point takes its neighbour's precision (its 1.0 was a placeholder).
    if (curve.size() >= 2) curve.back().second = curve[curve.size() - 2].second;
    // Step 4: trapezoids.
    double ap = 0.0;
    for (std::size_t i = 1; i < curve.size(); ++i) {
        ap += 0.5 * (curve[i - 1].second + curve[i].second) * (curve[i - 1].first - curve[i].first);
    }
    return std::clamp(ap, 0.0, 1.0);  // the sum of many trapezoids can overshoot 1 by an ulp
}

double interp_right_zero(double x, const std::vector<double>& xp, const std::vector<double>& fp) {
    if (xp.empty()) return 0.0;
    if (x < xp.front()) return fp.front();
    if (x == xp.back()) return fp.back();
    if (x > xp.back()) return 0.0;
    // The last j with xp[j] <= x (xp non-decreasing); then x < xp[j + 1].
    const std::size_t j =
        static_cast<std::size_t>(std::upper_bound(xp.begin(), xp.end(), x) - xp.begin()) - 1;
    const double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    return fp[j] + slope * (x - xp[j]);
}

double nuscenes_average_precision(const std::vector<double>& precision,
                                  const std::vector<double>& recall,
                                  double min_recall,
                                  double min_precision) {
    if (precision.empty()) return 0.0;
    constexpr int kPoints = 101;
    const int first = static_cast<int>(std::lround(100.0 * min_recall)) + 1;
    double sum = 0.0;
    int count = 0;
    for (int i = first; i < kPoints; ++i) {
        // np.linspace(0, 1, 101): i * 0.01, with the last point exactly 1.
        const double x = i == kPoints - 1 ? 1.0 : i * 0.01;
        const double p = interp_right_zero(x, recall, precision);
        sum += std::max(0.0, p - min_precision);
        ++count;
    }
    return count == 0 ? 0.0 : std::clamp(sum / count / (1.0 - min_precision), 0.0, 1.0);
}

}  // namespace zopp::eval
