// SPDX-License-Identifier: MIT
#include "zopp/ground/pose_level.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <tuple>

#include <Eigen/Dense>

namespace zopp::ground {
namespace {

// One frame's ground in one world cell: the mean of its kept cells there.
struct Observation {
    std::int64_t cx = 0;
    std::int64_t cy = 0;
    std::size_t frame = 0;
    double x = 0.0;  ///< vehicle frame, divided by the radius (conditioning)
    double y = 0.0;
    double z_world = 0.0;
    double count = 0.0;
};

std::vector<Observation> observations(std::span<const GroundModel> grounds,
                                      std::span<const core::SE3> poses,
                                      const PoseLevelConfig& config) {
    std::vector<Observation> obs;
    for (std::size_t f = 0; f < grounds.size(); ++f) {
        const GroundModel& g = grounds[f];
        const std::size_t first = obs.size();
        for (std::size_t j = 0; j < g.ny; ++j) {
            for (std::size_t i = 0; i < g.nx; ++i) {
                if (g.kept[j * g.nx + i] == 0) continue;
                const double x = g.x0_m + (static_cast<double>(i) + 0.5) * g.cell_m;
                const double y = g.y0_m + (static_cast<double>(j) + 0.5) * g.cell_m;
                if (std::hypot(x, y) > config.radius_m) continue;
                const Eigen::Vector3d w =
                    poses[f] * Eigen::Vector3d(x, y, g.height_m[j * g.nx + i]);
                obs.push_back({static_cast<std::int64_t>(std::floor(w.x() / config.world_cell_m)),
                               static_cast<std::int64_t>(std::floor(w.y() / config.world_cell_m)),
                               f, x / config.radius_m, y / config.radius_m, w.z(), 1.0});
            }
        }
        // Merge this frame's cells that share a world cell into one observation (their mean).
        auto key = [](const Observation& o) { return std::tie(o.cx, o.cy); };
        std::sort(obs.begin() + static_cast<std::ptrdiff_t>(first), obs.end(),
                  [&](const Observation& a, const Observation& b) { return key(a) < key(b); });
        std::size_t out = first;
        for (std::size_t k = first; k < obs.size(); ++k) {
            if (out > first && key(obs[out - 1]) == key(obs[k])) {
                Observation& m = obs[out - 1];
                m.x += obs[k].x;
                m.y += obs[k].y;
                m.z_world += obs[k].z_world;
                m.count += 1.0;
            } else {
                obs[out++] = obs[k];
            }
        }
        obs.resize(out);
        for (std::size_t k = first; k < obs.size(); ++k) {
            obs[k].x /= obs[k].count;
            obs[k].y /= obs[k].count;
            obs[k].z_world /= obs[k].count;
        }
    }
    std::sort(obs.begin(), obs.end(), [](const Observation& a, const Observation& b) {
        return std::tie(a.cx, a.cy, a.frame) < std::tie(b.cx, b.cy, b.frame);
    });
    return obs;
}

// Calls fn(begin, end) for each run of observations in one world cell seen by >= 2 of them.
template <typename Fn>
void for_cells(const std::vector<Observation>& obs, const std::vector<std::uint8_t>& use, Fn fn) {
    std::vector<std::size_t> members;
    for (std::size_t b = 0; b < obs.size();) {
        std::size_t e = b;
        members.clear();
        while (e < obs.size() && obs[e].cx == obs[b].cx && obs[e].cy == obs[b].cy) {
            if (use[e] != 0) members.push_back(e);
            ++e;
        }
        if (members.size() >= 2) fn(members);
        b = e;
    }
}

// The unknowns of observation o's frame, times o's coordinates: J_o (block, 3 values).
std::size_t block(const Observation& o, std::size_t per_frame) {
    return o.frame * per_frame;
}

Eigen::VectorXd solve(const std::vector<Observation>& obs,
                      const std::vector<std::uint8_t>& use,
                      std::size_t frames,
                      std::size_t per_frame) {
    const auto n = static_cast<Eigen::Index>(frames * per_frame);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    auto jac = [&](const Observation& o) {
        return Eigen::Vector3d(1.0, o.x, o.y).head(static_cast<Eigen::Index>(per_frame)).eval();
    };
    for_cells(obs, use, [&](const std::vector<std::size_t>& m) {
        // sum_i (z_i + J_i t - mean)^2 = (z + J t)^T (I - 1 1^T / n) (z + J t)
        const double inv = 1.0 / static_cast<double>(m.size());
        double z_mean = 0.0;
        for (const std::size_t i : m)
            z_mean += obs[i].z_world * inv;
        for (const std::size_t i : m) {
            const auto bi = static_cast<Eigen::Index>(block(obs[i], per_frame));
            const Eigen::VectorXd ji = jac(obs[i]);
            rhs.segment(bi, ji.size()) -= ji * (obs[i].z_world - z_mean);
            for (const std::size_t j : m) {
                const auto bj = static_cast<Eigen::Index>(block(obs[j], per_frame));
                const double w = (i == j ? 1.0 : 0.0) - inv;
                A.block(bi, bj, ji.size(), ji.size()) += w * ji * jac(obs[j]).transpose();
            }
        }
    });
    // Three motions of every frame together leave the fused ground consistent: a common height
    // offset (the datum) and a common tilt of the world (the frames' ground tilts with it, and
    // their offsets follow the tilt along the drive). The ground cannot fix them; the poses'
    // attitude (from an IMU) can: a weak prior holds the tilts at 0 (1e-3 of the data's mean
    // weight, so a tilt the data asks for is barely biased) and a tinier one the offsets.
    const double scale = A.diagonal().cwiseAbs().mean() + 1.0;
    for (Eigen::Index k = 0; k < n; ++k)
        A(k, k) += (per_frame == 3 && k % 3 != 0 ? 1e-3 : 1e-9) * scale;
    return A.ldlt().solve(rhs);
}

// Residuals of the used observations about their cells' corrected means (NaN where unused).
std::vector<double> residuals(const std::vector<Observation>& obs,
                              const std::vector<std::uint8_t>& use,
                              const Eigen::VectorXd& t,
                              std::size_t per_frame) {
    std::vector<double> r(obs.size(), std::nan(""));
    auto corrected = [&](const Observation& o) {
        const auto b = static_cast<Eigen::Index>(block(o, per_frame));
        double z = o.z_world + t[b];
        if (per_frame == 3) z += t[b + 1] * o.x + t[b + 2] * o.y;
        return z;
    };
    for_cells(obs, use, [&](const std::vector<std::size_t>& m) {
        double mean = 0.0;
        for (const std::size_t i : m)
            mean += corrected(obs[i]) / static_cast<double>(m.size());
        for (const std::size_t i : m)
            r[i] = corrected(obs[i]) - mean;
    });
    return r;
}

double rms(const std::vector<double>& r) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const double v : r) {
        if (std::isnan(v)) continue;
        sum += v * v;
        ++n;
    }
    return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}

// Drops the observations whose residual is an outlier (config.outlier_sigmas robust sigmas).
void drop_outliers(const std::vector<double>& r, double sigmas, std::vector<std::uint8_t>& use) {
    std::vector<double> a;
    for (const double v : r)
        if (!std::isnan(v)) a.push_back(std::abs(v));
    if (a.empty()) return;
    const auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
    std::nth_element(a.begin(), mid, a.end());
    const double limit = std::max(sigmas * 1.4826 * *mid, 1e-3);
    for (std::size_t i = 0; i < r.size(); ++i)
        if (!std::isnan(r[i]) && std::abs(r[i]) > limit) use[i] = 0;
}

}  // namespace

PoseLevelResult level_poses(std::span<const GroundModel> grounds,
                            std::span<const core::SE3> T_world_vehicle,
                            const PoseLevelConfig& config) {
    if (grounds.size() != T_world_vehicle.size()) {
        throw std::invalid_argument("level_poses: one ground model per pose expected");
    }
    const std::size_t frames = grounds.size();
    const std::size_t per_frame = config.tilt ? 3 : 1;
    const std::vector<Observation> obs = observations(grounds, T_world_vehicle, config);
    std::vector<std::uint8_t> use(obs.size(), 1U);
    Eigen::VectorXd t = solve(obs, use, frames, per_frame);
    drop_outliers(residuals(obs, use, t, per_frame), config.outlier_sigmas, use);
    t = solve(obs, use, frames, per_frame);

    PoseLevelResult result;
    result.rms_before_m = rms(residuals(obs, use, Eigen::VectorXd::Zero(t.size()), per_frame));
    result.rms_after_m = rms(residuals(obs, use, t, per_frame));
    result.observations = static_cast<std::size_t>(std::count(use.begin(), use.end(), 1U));
    result.applied = result.rms_before_m > config.apply_above_m;
    if (!result.applied) t.setZero();
    double mean_dz = 0.0;
    for (std::size_t f = 0; f < frames; ++f)
        mean_dz += t[static_cast<Eigen::Index>(f * per_frame)] / static_cast<double>(frames);
    for (std::size_t f = 0; f < frames; ++f) {
        const auto b = static_cast<Eigen::Index>(f * per_frame);
        const double dz = t[b] - mean_dz;
        const double a = per_frame == 3 ? t[b + 1] / config.radius_m : 0.0;  // dz / dx
        const double c = per_frame == 3 ? t[b + 2] / config.radius_m : 0.0;  // dz / dy
        // z' = z + a x + c y: the rotation by omega = (c, -a, 0) (omega x p has z = a x + c y).
        const Eigen::Vector3d omega(c, -a, 0.0);
        const double angle = omega.norm();
        const Eigen::Matrix3d R = angle > 0.0
                                      ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
        const core::SE3& T = T_world_vehicle[f];
        if (!result.applied) {
            result.T_world_vehicle.push_back(T);
            result.dz_m.push_back(0.0);
            result.pitch_rad.push_back(0.0);
            result.roll_rad.push_back(0.0);
            continue;
        }
        // The lift is applied in the world (along world z), the tilt about the vehicle origin.
        const core::SE3 lifted(T.rotation(), T.translation() + Eigen::Vector3d(0.0, 0.0, dz));
        result.T_world_vehicle.push_back(lifted * core::SE3(R, Eigen::Vector3d::Zero()));
        result.dz_m.push_back(dz);
        result.pitch_rad.push_back(omega.y());
        result.roll_rad.push_back(omega.x());
    }
    return result;
}

GroundModel build_level_ground(std::span<const core::PointXYZI> points,
                               std::span<const core::PointLabel> labels,
                               const PoseLevelConfig& config) {
    GroundConfig ground;
    ground.max_range_m = config.radius_m;
    return build_ground_model(points, labels, ground);
}

}  // namespace zopp::ground
