// SPDX-License-Identifier: MIT
#include "zopp/boxes/beams.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace zopp::boxes {

namespace {

// The common spinning LiDARs have 16 to 128 beams; a frame's beams are counted, this only sets
// what "a beam's average share" means for BeamConfig::min_share.
constexpr double kTypicalBeams = 64.0;
// A return this much farther than p shows the beam went on past p: twice the range noise of
// the common sensors (2-3 cm), with room for the return's position within its azimuth bin.
constexpr double kPassedOver_m = 0.1;
// How far beside an object's silhouette (azimuth bins of 0.5 degrees: 3 degrees, 1 m at 20 m)
// the background a beam returns from counts as the background behind the object.
constexpr int kBesideBins = 6;
// An estimated beam fits the table within this share of the table's spacing there.
constexpr double kFitShare = 0.25;
// A table of one beam has no spacing to take half of: an estimated beam within this of it is
// the same beam (half of the 1.33-degree spacing of the sparsest common pattern, the HDL-32E's).
constexpr double kLoneBeamMatch_rad = 0.67 * std::numbers::pi / 180.0;

double median_of(std::vector<double>::const_iterator a, std::vector<double>::const_iterator b) {
    return *(a + (b - a) / 2);  // sorted input
}

}  // namespace

std::vector<double> estimate_beam_elevations(std::span<const core::PointXYZI> points_vehicle,
                                             const core::SE3& T_vehicle_lidar,
                                             const BeamConfig& config) {
    const core::SE3 T_lidar_vehicle = T_vehicle_lidar.inverse();
    std::vector<double> e;
    e.reserve(points_vehicle.size());
    for (const core::PointXYZI& p : points_vehicle) {
        const Eigen::Vector3d q = T_lidar_vehicle * Eigen::Vector3d(p.x, p.y, p.z);
        const double r = q.head<2>().norm();
        if (r >= config.min_range_m && q.allFinite()) e.push_back(std::atan2(q.z(), r));
    }
    std::vector<double> beams;
    if (e.size() < 100) return beams;
    std::sort(e.begin(), e.end());
    const double min_count = config.min_share * static_cast<double>(e.size()) / kTypicalBeams;
    std::size_t start = 0;
    for (std::size_t i = 1; i <= e.size(); ++i) {
        if (i < e.size() && e[i] - e[i - 1] <= config.gap_rad) continue;
        if (static_cast<double>(i - start) >= min_count)
            beams.push_back(median_of(e.begin() + static_cast<std::ptrdiff_t>(start),
                                      e.begin() + static_cast<std::ptrdiff_t>(i)));
        start = i;
    }
    return beams;
}

namespace {

int azimuth_bin(const Eigen::Vector3d& q_lidar) {
    const double u =
        (std::atan2(q_lidar.y(), q_lidar.x()) + std::numbers::pi) / (2.0 * std::numbers::pi);
    return std::min(static_cast<int>(kAzimuthBins) - 1,
                    static_cast<int>(u * static_cast<double>(kAzimuthBins)));
}

int wrapped(int bin) {
    const auto n = static_cast<int>(kAzimuthBins);
    return ((bin % n) + n) % n;
}

// The beam nearest the elevation el, if within gap_rad.
std::optional<std::size_t> beam_of(std::span<const double> e, double el, double gap_rad) {
    if (e.empty()) return std::nullopt;
    const auto it = std::lower_bound(e.begin(), e.end(), el);
    auto b = static_cast<std::size_t>(it - e.begin());
    if (b == e.size() || (b > 0 && el - e[b - 1] < e[b] - el)) --b;
    if (std::abs(el - e[b]) > gap_rad) return std::nullopt;
    return b;
}

// What beam b returned in bin `bin`, for an object whose highest return lies at horizontal
// range r_m and whose silhouette spans the bins [lo, hi] relative to `bin`.
struct Above {
    enum Kind { kPassed, kStopped, kSilent } kind = kStopped;
    double beside_silent = 1.0;  ///< kSilent: how often the beam is silent beside the object
};

Above above(const LidarBeams& l, std::size_t b, int bin, int lo, int hi, double r_m) {
    const auto row = static_cast<std::ptrdiff_t>(b * kAzimuthBins);
    const auto farthest = [&](int k) {
        return static_cast<double>(l.farthest_m[static_cast<std::size_t>(row + wrapped(k))]);
    };
    const double here = farthest(bin);
    if (here > r_m + kPassedOver_m) return {Above::kPassed};  // went on past the object
    if (here > 0.0) return {Above::kStopped};  // hit the object or something in front of it
    // Nothing: how often does this beam return nothing where it passes the object's range
    // just beside it (bins with a nearer return say nothing of that)?
    std::size_t silent = 0, beyond = 0;
    for (int k = 1; k <= kBesideBins; ++k) {
        for (const double f : {farthest(bin + lo - k), farthest(bin + hi + k)}) {
            if (f > r_m + kPassedOver_m) ++beyond;
            if (f == 0.0) ++silent;
        }
    }
    return {Above::kSilent,
            (static_cast<double>(silent) + 1.0) / (static_cast<double>(silent + beyond) + 2.0)};
}

// Signed bin offset of a from b, in [-kAzimuthBins / 2, kAzimuthBins / 2).
int bin_offset(int a, int b) {
    const auto half = static_cast<int>(kAzimuthBins) / 2;
    return wrapped(a - b + half) - half;
}

}  // namespace

std::vector<double> beams_with_table(const std::vector<double>& estimated_rad,
                                     std::span<const double> table_rad) {
    if (table_rad.empty()) return estimated_rad;
    const auto half_gap = [&](std::size_t t) {  // half the spacing to the nearer neighbour
        double g = std::numeric_limits<double>::infinity();
        if (t > 0) g = table_rad[t] - table_rad[t - 1];
        if (t + 1 < table_rad.size()) g = std::min(g, table_rad[t + 1] - table_rad[t]);
        return std::isfinite(g) ? 0.5 * g : kLoneBeamMatch_rad;
    };
    // The table fits when most estimated beams lie within a quarter of the table's spacing of
    // one of its beams: a unit's offsets from its datasheet (0.1 degree on the nuScenes sample,
    // 0.07 on AV2's) are well inside, another sensor's pattern is not.
    std::size_t fitting = 0;
    for (const double e : estimated_rad) {
        const std::optional<std::size_t> t =
            beam_of(table_rad, e, std::numeric_limits<double>::infinity());  // the nearest
        if (t && std::abs(e - table_rad[*t]) <= kFitShare * 2.0 * half_gap(*t)) ++fitting;
    }
    if (2 * fitting < estimated_rad.size()) return estimated_rad;  // not this sensor's table
    std::vector<double> beams(table_rad.begin(), table_rad.end());
    for (std::size_t t = 0; t < table_rad.size(); ++t)
        if (const std::optional<std::size_t> b = beam_of(estimated_rad, table_rad[t], half_gap(t)))
            beams[t] = estimated_rad[*b];
    // Two table beams may have taken the same estimate where a frame merged them: one beam.
    std::sort(beams.begin(), beams.end());
    beams.erase(std::unique(beams.begin(), beams.end()), beams.end());
    return beams;
}

LidarBeams lidar_beams(std::span<const core::PointXYZI> points_vehicle,
                       const core::SE3& T_vehicle_lidar,
                       const BeamConfig& config) {
    return lidar_beams(points_vehicle, T_vehicle_lidar, config, {});
}

LidarBeams lidar_beams(std::span<const core::PointXYZI> points_vehicle,
                       const core::SE3& T_vehicle_lidar,
                       const BeamConfig& config,
                       std::span<const double> table_rad) {
    LidarBeams l{T_vehicle_lidar,
                 beams_with_table(estimate_beam_elevations(points_vehicle, T_vehicle_lidar, config),
                                  table_rad),
                 {}};
    if (l.elevations_rad.empty() || !config.read_above) return l;
    l.farthest_m.assign(l.elevations_rad.size() * kAzimuthBins, 0.0F);
    const core::SE3 T_lidar_vehicle = T_vehicle_lidar.inverse();
    for (const core::PointXYZI& p : points_vehicle) {
        const Eigen::Vector3d q = T_lidar_vehicle * Eigen::Vector3d(p.x, p.y, p.z);
        const double r = q.head<2>().norm();
        if (!(r >= config.min_range_m) || !q.allFinite()) continue;
        const auto b = beam_of(l.elevations_rad, std::atan2(q.z(), r), config.gap_rad);
        if (!b) continue;
        float& f = l.farthest_m[*b * kAzimuthBins + static_cast<std::size_t>(azimuth_bin(q))];
        f = std::max(f, static_cast<float>(r));
    }
    return l;
}

BeamCeiling beam_ceiling(const Eigen::Vector3d& p_vehicle,
                         std::span<const Eigen::Vector3d> object_vehicle,
                         std::span<const LidarBeams> lidars,
                         const BeamConfig& config) {
    const double gap_rad = config.gap_rad;
    BeamCeiling c;
    for (const LidarBeams& l : lidars) {
        const std::vector<double>& e = l.elevations_rad;
        if (e.empty()) continue;
        const core::SE3 T_lidar_vehicle = l.T_vehicle_lidar.inverse();
        const Eigen::Vector3d q = T_lidar_vehicle * p_vehicle;
        const double r = q.head<2>().norm();
        const double el = std::atan2(q.z(), r);
        const bool recorded = l.farthest_m.size() == e.size() * kAzimuthBins;
        const int bin = azimuth_bin(q);
        int lo = 0, hi = 0;  // the object's silhouette, bins relative to p's
        for (const Eigen::Vector3d& o : object_vehicle) {
            const int d = bin_offset(azimuth_bin(T_lidar_vehicle * o), bin);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
        const auto z_over = [&](std::ptrdiff_t b) {
            const Eigen::Vector3d over(q.x(), q.y(), r * std::tan(e[static_cast<std::size_t>(b)]));
            return (l.T_vehicle_lidar * over).z();
        };
        // "Above" in the vehicle frame: an upside-down LiDAR's lower beams (its z axis down).
        const bool upright = l.T_vehicle_lidar.rotation()(2, 2) >= 0.0;
        const auto n = static_cast<std::ptrdiff_t>(e.size());
        std::ptrdiff_t b = upright
                               ? std::upper_bound(e.begin(), e.end(), el + gap_rad) - e.begin()
                               : std::lower_bound(e.begin(), e.end(), el - gap_rad) - e.begin() - 1;
        for (; b >= 0 && b < n; b += upright ? 1 : -1) {
            const Above a = recorded && config.read_above
                                ? above(l, static_cast<std::size_t>(b), bin, lo, hi, r)
                                : Above{Above::kPassed};
            if (a.kind == Above::kPassed) {
                c.passed_z = std::min(c.passed_z, z_over(b));
                break;
            }
            if (a.kind == Above::kSilent && z_over(b) < c.silent_z) {
                c.silent_z = z_over(b);
                c.beside_silent = a.beside_silent;
            }
        }
    }
    if (c.silent_z >= c.passed_z) c.silent_z = std::numeric_limits<double>::infinity();
    return c;
}

double silent_share(std::span<const Eigen::Vector3d> object_vehicle,
                    std::span<const LidarBeams> lidars,
                    double gap_rad) {
    std::size_t silent = 0, returned = 0;
    bool any = false;
    std::vector<std::pair<std::size_t, int>> cells;  // (beam, bin) of the object's returns
    for (const LidarBeams& l : lidars) {
        const std::vector<double>& e = l.elevations_rad;
        if (e.empty() || l.farthest_m.size() != e.size() * kAzimuthBins) continue;
        any = true;
        const core::SE3 T_lidar_vehicle = l.T_vehicle_lidar.inverse();
        cells.clear();
        for (const Eigen::Vector3d& o : object_vehicle) {
            const Eigen::Vector3d q = T_lidar_vehicle * o;
            const auto b = beam_of(e, std::atan2(q.z(), q.head<2>().norm()), gap_rad);
            if (b) cells.emplace_back(*b, azimuth_bin(q));
        }
        if (cells.empty()) continue;
        // Per beam, the bins between its own outermost returns of the object: a silhouette is
        // no rectangle (a cabin is narrower than the body, a head than the shoulders), so the
        // cells beside a row's returns may be beside the object.
        std::sort(cells.begin(), cells.end());
        for (std::size_t i = 0; i < cells.size();) {
            std::size_t j = i;
            int lo = 0, hi = 0;
            while (j < cells.size() && cells[j].first == cells[i].first) {
                lo = std::min(lo, bin_offset(cells[j].second, cells[i].second));
                hi = std::max(hi, bin_offset(cells[j].second, cells[i].second));
                ++j;
            }
            const std::size_t b = cells[i].first;
            for (int d = lo; d <= hi; ++d) {
                const int k = wrapped(cells[i].second + d);
                if (std::binary_search(cells.begin() + static_cast<std::ptrdiff_t>(i),
                                       cells.begin() + static_cast<std::ptrdiff_t>(j),
                                       std::make_pair(b, k)))
                    ++returned;
                else if (l.farthest_m[b * kAzimuthBins + static_cast<std::size_t>(k)] == 0.0F)
                    ++silent;  // cells with another return (a gap, a nearer thing) say nothing
            }
            i = j;
        }
    }
    if (!any) return 0.5;
    return (static_cast<double>(silent) + 1.0) / (static_cast<double>(silent + returned) + 2.0);
}

}  // namespace zopp::boxes
