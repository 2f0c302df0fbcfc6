// SPDX-License-Identifier: MIT
#include "zopp/boxes/height.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "zopp/boxes/quantile.hpp"

namespace zopp::boxes {

namespace {

double normal_pdf(double x) {
    return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
}
double normal_cdf(double x) {
    return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

}  // namespace

double expected_height(double lo_m, double hi_m, const HeightPrior& prior) {
    if (!(hi_m > lo_m)) return lo_m;
    if (!(prior.sd_m > 0.0)) return std::isfinite(hi_m) ? 0.5 * (lo_m + hi_m) : lo_m;
    const double a = (lo_m - prior.mean_m) / prior.sd_m;
    const double b = std::isfinite(hi_m) ? (hi_m - prior.mean_m) / prior.sd_m : 40.0;
    const double z = normal_cdf(b) - normal_cdf(a);
    // Far in a tail the mass underflows: the bound nearer the prior is the answer.
    if (!(z > 1e-12)) return a > 0.0 ? lo_m : hi_m;
    const double mean = prior.mean_m + prior.sd_m * (normal_pdf(a) - normal_pdf(b)) / z;
    return std::clamp(mean, lo_m, std::isfinite(hi_m) ? hi_m : mean);
}

double expected_height(double lo_m,
                       double hi_m,
                       std::span<const HeightStep> steps,
                       const HeightPrior& prior) {
    if (!(hi_m > lo_m) || !(prior.sd_m > 0.0) || steps.empty())
        return expected_height(lo_m, hi_m, prior);
    // Segments between the steps inside (lo, hi): each has the prior's mass there times the
    // factors of the steps below it, and the prior's mean there.
    std::vector<double> cuts{lo_m, hi_m};
    for (const HeightStep& s : steps)
        if (s.at_m > lo_m && s.at_m < hi_m) cuts.push_back(s.at_m);
    std::sort(cuts.begin(), cuts.end());
    const auto cdf = [&](double x) {
        return std::isfinite(x) ? normal_cdf((x - prior.mean_m) / prior.sd_m) : 1.0;
    };
    double mass = 0.0, moment = 0.0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        double w = 1.0;
        for (const HeightStep& s : steps)
            if (s.at_m <= cuts[k]) w *= s.factor;
        const double m = w * (cdf(cuts[k + 1]) - cdf(cuts[k]));
        mass += m;
        moment += m * expected_height(cuts[k], cuts[k + 1], prior);
    }
    // All the mass underflows far in a tail: the plain truncated mean's fallback.
    if (!(mass > 1e-12)) return expected_height(lo_m, hi_m, prior);
    return std::clamp(moment / mass, lo_m, std::isfinite(hi_m) ? hi_m : moment / mass);
}

HeightInterval combine_intervals(std::span<const HeightInterval> views, double q) {
    HeightInterval out;
    if (views.empty()) return out;
    std::vector<double> lo, hi;
    for (const HeightInterval& v : views) {
        lo.push_back(v.at_least_m);
        hi.push_back(v.at_most_m);
    }
    out.at_least_m = quantile_in_place(lo, q);
    // Quantiles of a sample with infinities: the finite ones decide while they are most.
    std::sort(hi.begin(), hi.end());
    const auto finite = static_cast<std::size_t>(
        std::count_if(hi.begin(), hi.end(), [](double v) { return std::isfinite(v); }));
    if (finite > 0 && static_cast<double>(finite) >= (1.0 - q) * static_cast<double>(hi.size())) {
        hi.resize(finite);
        out.at_most_m = quantile_in_place(hi, 1.0 - q);
    }
    out.at_most_m = std::max(out.at_most_m, out.at_least_m);
    return out;
}

}  // namespace zopp::boxes
