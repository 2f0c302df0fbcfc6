// SPDX-License-Identifier: MIT
// Average precision from a precision/recall curve, in the two conventions zopp reports.
#pragma once

#include <vector>

namespace zopp::eval {

/// Waymo's ComputeMeanAveragePrecision (metrics/metrics_utils.cc): the monotone precision
/// envelope swept from high recall to low, extra points every recall_delta where the recalls
/// are further apart (carrying the envelope of the higher side), the recall-0 point given its
/// neighbour's precision, and the trapezoid rule over recall. Inputs are paired, any order.
[[nodiscard]] double waymo_average_precision(const std::vector<double>& precisions,
                                             const std::vector<double>& recalls,
                                             double recall_delta = 0.05);

/// numpy's interp(x, xp, fp, right=0): left of xp[0] gives fp[0], right of xp.back() gives 0.
[[nodiscard]] double interp_right_zero(double x,
                                       const std::vector<double>& xp,
                                       const std::vector<double>& fp);

/// nuScenes calc_ap (eval/detection/algo.py): precision interpolated onto 101 recall points
/// (no envelope), the points at recall <= min_recall dropped, min_precision subtracted and
/// clipped at 0, the mean normalised by 1 - min_precision. precision/recall: the cumulative
/// curve over score-sorted predictions.
[[nodiscard]] double nuscenes_average_precision(const std::vector<double>& precision,
                                                const std::vector<double>& recall,
                                                double min_recall = 0.1,
                                                double min_precision = 0.1);

}  // namespace zopp::eval
