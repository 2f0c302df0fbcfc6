// SPDX-License-Identifier: MIT
#include "zopp/completion/completion.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace zopp::completion {

std::array<SizePrior, core::kNumClasses> default_size_priors() {
    std::array<SizePrior, core::kNumClasses> p{};
    using core::ClassId;
    const auto set = [&](ClassId c, double l, double w, double h) {
        p[static_cast<std::size_t>(c)] = {l, w, h};
    };
    // Lyft Level 5 class means (mmdetection3d, configs/regnet/
    // hv_pointpillars_regnet-400mf_secfpn_sbn-all_2x8_2x_lyft-3d.py, anchor sizes w, l, h).
    set(ClassId::kCar, 4.75, 1.92, 1.71);
    set(ClassId::kTruck, 10.24, 2.84, 3.44);
    set(ClassId::kBus, 12.70, 2.92, 3.42);
    set(ClassId::kOtherVehicle, 8.17, 2.75, 3.20);
    set(ClassId::kPedestrian, 0.80, 0.76, 1.76);
    set(ClassId::kBicycle, 1.76, 0.63, 1.44);
    set(ClassId::kMotorcycle, 2.35, 0.96, 1.59);
    // A motorcyclist's box encloses rider and machine: Lyft's motorcycle (its boxes include
    // the rider); a bicyclist's: Waymo's cyclist mean (mmdetection3d,
    // configs/_base_/models/hv_pointpillars_secfpn_waymo.py).
    set(ClassId::kMotorcyclist, 2.35, 0.96, 1.59);
    set(ClassId::kBicyclist, 1.81, 0.84, 1.77);
    // Signs, traffic lights, poles and cones: no completion (thin or round, seen whole).
    return p;
}

SizePrior with_spreads(SizePrior p) {
    // Trucks, buses and other vehicles span box vans to articulated buses and semi-trailers
    // (5 to 18 m): three times a car's relative spread.
    const double fraction =
        p.length_m > 6.0 ? 3.0 * kDefaultSpreadFraction : kDefaultSpreadFraction;
    const auto fill = [fraction](double& sd, double size) {
        if (!(sd > 0.0)) sd = fraction * size;
    };
    fill(p.length_sd_m, p.length_m);
    fill(p.width_sd_m, p.width_m);
    fill(p.height_sd_m, p.height_m);
    return p;
}

namespace {

class IdentityCompleter final : public PointCompleter {
  public:
    CompletionResult complete(const CompletionRequest& request) const override {
        return {{request.points.begin(), request.points.end()}, false, false};
    }
};

class GeometricCompleter final : public PointCompleter {
  public:
    explicit GeometricCompleter(const CompletionConfig& config) : config_(config) {}

    CompletionResult complete(const CompletionRequest& request) const override {
        CompletionResult out;
        out.points.assign(request.points.begin(), request.points.end());
        if (request.points.empty()) return out;
        const SizePrior prior =
            request.prior.value_or(config_.priors[static_cast<std::size_t>(request.class_id)]);
        // Along y (across the long axis): the centre line.
        if (config_.mirror_long_axis) {
            const std::optional<double> axis = mirror_axis(request, 1, prior.width_m);
            if (axis) {
                mirror(out.points, request.points.size(), 1, *axis);
                out.completed_width = true;
            }
        }
        if (config_.mirror_short_axis && config_.use_size_priors) {
            const std::optional<double> axis = mirror_axis(request, 0, prior.length_m);
            if (axis) {
                mirror(out.points, out.points.size(), 0, *axis);
                out.completed_length = true;
            }
        }
        return out;
    }

  private:
    // The mirror axis along dimension `dim` (0 = x, 1 = y), or nullopt when nothing is hidden:
    // the viewpoints are on both sides of the object, or the points already span the prior.
    std::optional<double> mirror_axis(const CompletionRequest& request,
                                      int dim,
                                      double prior_extent_m) const {
        double lo = std::numeric_limits<double>::infinity();
        double hi = -lo;
        for (const Eigen::Vector3d& p : request.points) {
            lo = std::min(lo, p[dim]);
            hi = std::max(hi, p[dim]);
        }
        // Which side was seen: every viewpoint must be beyond the same end.
        int side = 0;  // -1: all viewpoints below lo, +1: all above hi
        for (const Eigen::Vector2d& v : request.viewpoints) {
            const int s = v[dim] < lo ? -1 : (v[dim] > hi ? 1 : 0);
            if (s == 0 || (side != 0 && s != side)) return std::nullopt;
            side = s;
        }
        if (side == 0) return std::nullopt;
        const double observed = hi - lo;
        double target = observed;
        if (config_.use_size_priors && prior_extent_m > 0.0)
            target = std::max(observed, config_.prior_fraction * prior_extent_m);
        else if (dim == 0)
            return std::nullopt;  // front-back needs the prior
        if (target <= observed + 1e-3) {
            // The near side was seen whole: mirror about the middle of what is seen only when
            // no prior says more (keeps the extent, adds the hidden face's points).
            if (config_.use_size_priors && prior_extent_m > 0.0) return std::nullopt;
        }
        // The near edge is the one facing the viewpoints; the hidden half lies beyond the axis.
        const double near = side < 0 ? lo : hi;
        return side < 0 ? near + 0.5 * target : near - 0.5 * target;
    }

    static void mirror(std::vector<Eigen::Vector3d>& points,
                       std::size_t count,
                       int dim,
                       double axis) {
        points.reserve(points.size() + count);
        for (std::size_t i = 0; i < count; ++i) {
            Eigen::Vector3d q = points[i];
            q[dim] = 2.0 * axis - q[dim];
            points.push_back(q);
        }
    }

    CompletionConfig config_;
};

}  // namespace

std::unique_ptr<PointCompleter> make_completer(const CompletionConfig& config) {
    if (!config.enabled) return make_identity_completer();
    if (config.method != "geometric")
        throw std::invalid_argument("completion.method: unknown method '" + config.method +
                                    "' (known: geometric)");
    return std::make_unique<GeometricCompleter>(config);
}

std::unique_ptr<PointCompleter> make_identity_completer() {
    return std::make_unique<IdentityCompleter>();
}

}  // namespace zopp::completion
