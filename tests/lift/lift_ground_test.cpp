// SPDX-License-Identifier: MIT
// Lift on a simulated 32-beam LiDAR (nuScenes' HDL-32E: beams 1.33 degrees apart from -30.67 to
// +10.67, 0.33 degrees along a ring, 1.84 m up): a pedestrian whose box-shaped mask bleeds onto
// the road around its feet (issue 17). Known answers: the pedestrian's returns are kept, the
// road's are shed by the ground filter.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "zopp/lift/lift.hpp"

namespace zopp::lift {
namespace {

constexpr double kSensorZ = 1.84;
constexpr double kPedX = 22.0;  // rings 0.51 m apart there
constexpr double kPedRadius = 0.25;
constexpr double kPedHeight = 1.75;

// The first hit of a ray from the sensor: the pedestrian's cylinder, else the road (z = 0).
bool cast(double elevation, double azimuth, Eigen::Vector3d& hit, bool& on_ped) {
    const Eigen::Vector3d o(0.0, 0.0, kSensorZ);
    const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth),
                            std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    // |(o + t d - c)_xy| = r with c = (kPedX, 0).
    const double a = d.x() * d.x() + d.y() * d.y();
    const double b = 2.0 * ((o.x() - kPedX) * d.x() + o.y() * d.y());
    const double c = (o.x() - kPedX) * (o.x() - kPedX) + o.y() * o.y() - kPedRadius * kPedRadius;
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
        const double t = (-b - std::sqrt(disc)) / (2.0 * a);
        const Eigen::Vector3d p = o + t * d;
        if (t > 0.0 && p.z() >= 0.0 && p.z() <= kPedHeight) {
            hit = p;
            on_ped = true;
            return true;
        }
    }
    if (d.z() >= 0.0) return false;
    hit = o + (-kSensorZ / d.z()) * d;
    on_ped = false;
    return hit.head<2>().norm() < 60.0;
}

core::CameraSensor front_camera() {
    Eigen::Matrix3d R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // OpenCV axes looking along vehicle +x
    return {"FRONT", core::PinholeCamera(800, 450, {600.0, 600.0, 399.5, 224.5}),
            core::SE3(R, Eigen::Vector3d(0.0, 0.0, 1.6))};
}

struct PedScene {
    std::vector<core::PointXYZI> points;
    std::vector<std::uint8_t> on_ped;
    core::CameraSensor camera = front_camera();
    std::vector<std::uint16_t> instance;
    std::vector<core::MaskTrack> tracks;

    PedScene() {
        const double deg = std::numbers::pi / 180.0;
        for (int beam = 0; beam < 32; ++beam) {
            for (double az = -20.0; az <= 20.0; az += 0.33) {
                Eigen::Vector3d p;
                bool ped = false;
                if (!cast((-30.67 + 1.33 * beam) * deg, az * deg, p, ped)) continue;
                points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z()), 0.5F});
                on_ped.push_back(ped ? 1 : 0);
            }
        }
        // The mask: the image rectangle of the pedestrian's box (0.7 m square, 1.75 m tall),
        // as a box-hull mask, which holds the road around and behind the feet.
        const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
        double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
        for (double dx : {-0.35, 0.35})
            for (double dy : {-0.35, 0.35})
                for (double z : {0.0, kPedHeight}) {
                    const auto px =
                        camera.model.project(T_camera_vehicle * Eigen::Vector3d(kPedX + dx, dy, z));
                    u0 = std::min(u0, px->x());
                    u1 = std::max(u1, px->x());
                    v0 = std::min(v0, px->y());
                    v1 = std::max(v1, px->y());
                }
        // A real mask bleeds further at its lower edge (issue 17): half the box's height more.
        const double bleed_px = 0.5 * (v1 - v0);
        v1 += bleed_px;
        u0 -= 0.3 * bleed_px;
        u1 += 0.3 * bleed_px;
        instance.assign(800 * 450, 0U);
        for (int v = 0; v < 450; ++v)
            for (int u = 0; u < 800; ++u)
                if (u >= u0 && u <= u1 && v >= v0 && v <= v1)
                    instance[static_cast<std::size_t>(v * 800 + u)] = 1;
        core::MaskTrack track;
        track.id = 1;
        track.class_id = core::ClassId::kPedestrian;
        track.global_id = 4;
        tracks = {track};
    }
    struct Tally {
        std::size_t ped_kept = 0, ped = 0, road_kept = 0;
    };
    [[nodiscard]] Tally tally(const LiftConfig& config) const {
        const std::vector<LiftCamera> cameras = {{&camera, instance, {}, tracks}};
        const LiftResult r = lift_points(points, cameras, config);
        Tally t;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const bool kept = r.labels[i].instance_id == 4;
            t.ped += on_ped[i];
            t.ped_kept += kept && on_ped[i] != 0 ? 1U : 0U;
            t.road_kept += kept && on_ped[i] == 0 ? 1U : 0U;
        }
        return t;
    }
};

TEST(LiftGround, SparsePedestrianIsKeptAndTheRoadInItsMaskIsShed) {
    const PedScene scene;
    LiftConfig config;
    config.parallax_filter = false;  // the road behind the feet is not far enough to be parallax
    const PedScene::Tally with = scene.tally(config);
    ASSERT_GE(with.ped, 10U);
    EXPECT_GE(with.ped_kept * 100, with.ped * 95) << with.ped_kept << " of " << with.ped;
    config.ground_filter = false;
    const PedScene::Tally without = scene.tally(config);
    ASSERT_GE(without.road_kept, 8U) << "the mask must bleed onto the road";
    EXPECT_LE(with.road_kept * 10, without.road_kept)
        << with.road_kept << " road points kept of " << without.road_kept;
}

TEST(LiftGround, FixedRadiusLosesTheSparsePedestrianTheSpacingRadiusKeepsIt) {
    const PedScene scene;
    LiftConfig config;
    config.parallax_filter = false;
    config.dbscan_eps_spacing = 0.0;  // the paper's fixed 0.3 m radius
    const PedScene::Tally fixed = scene.tally(config);
    config.dbscan_eps_spacing = LiftConfig{}.dbscan_eps_spacing;
    const PedScene::Tally spaced = scene.tally(config);
    EXPECT_LT(fixed.ped_kept * 2, fixed.ped) << fixed.ped_kept << " of " << fixed.ped;
    EXPECT_EQ(spaced.ped_kept, spaced.ped);
}

}  // namespace
}  // namespace zopp::lift
