// SPDX-License-Identifier: MIT
#include "zopp/synth/frame.hpp"

#include <cmath>

#include "zopp/synth/lidar.hpp"
#include "zopp/synth/occupancy_truth.hpp"
#include "zopp/synth/scene.hpp"

namespace zopp::synth {

std::vector<std::vector<Eigen::Vector3f>> camera_ray_tables(const World& world) {
    std::vector<std::vector<Eigen::Vector3f>> tables;
    for (const core::CameraSensor& camera : world.sensors.cameras)
        tables.push_back(pixel_rays(camera.model));
    return tables;
}

ParallaxStats count_parallax(const Scene& scene,
                             const core::PointCloud& cloud,
                             const std::vector<core::PointLabel>& labels,
                             const std::vector<CameraView>& views,
                             double margin_m) {
    const World& world = scene.world();
    const core::SE3& T_world_vehicle = world.ego_poses[scene.frame()].T_world_vehicle;
    ParallaxStats stats;
    for (std::size_t c = 0; c < views.size(); ++c) {
        const core::CameraSensor& sensor = world.sensors.cameras[c];
        const core::SE3 T_camera_vehicle = sensor.T_vehicle_camera.inverse();
        const Eigen::Vector3d camera_world =
            T_world_vehicle * sensor.T_vehicle_camera.translation();
        const auto w = static_cast<std::size_t>(sensor.model.width_px());
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Eigen::Vector3f p_vehicle = cloud.xyz(i);
            const Eigen::Vector3d p_camera = T_camera_vehicle * p_vehicle;
            const auto pixel = sensor.model.project(p_camera);
            if (!pixel || !sensor.model.in_image(*pixel)) continue;
            const auto u = static_cast<std::size_t>(std::lround(pixel->x()));
            const auto v = static_cast<std::size_t>(std::lround(pixel->y()));
            const std::size_t k = v * w + u;
            const std::uint16_t mask = views[c].instance[k];
            if (mask == 0 || mask == labels[i].instance_id) continue;
            const double distance = p_camera.norm();
            if (distance <= static_cast<double>(views[c].range_m[k]) + margin_m) continue;
            const Eigen::Vector3d to_point = T_world_vehicle * p_vehicle - camera_world;
            const Ray ray{camera_world, to_point / distance};
            const auto blocker = scene.cast(ray, distance - margin_m);
            if (!blocker || blocker->instance != mask) continue;
            ++stats.points;
            ++stats.per_camera[c];
            if (labels[i].instance_id != 0) ++stats.thing_points;
        }
    }
    return stats;
}

SynthFrame generate_frame(const World& world,
                          std::size_t index,
                          const std::vector<std::vector<Eigen::Vector3f>>& rays) {
    const Scene scene(world, index);
    SynthFrame out;
    out.frame.pose = world.ego_poses[index];

    LidarSweep sweep = simulate_lidar(scene);
    for (std::size_t c = 0; c < world.sensors.cameras.size(); ++c)
        out.views.push_back(render_camera(scene, c, rays[c]));
    out.occupancy = occupancy_truth(scene, sweep, out.views, rays);

    // Boxes of every thing in range, with the number of its LiDAR points.
    std::vector<std::uint32_t> points_per_track(world.agents.size() + 1, 0);
    for (const core::PointLabel& label : sweep.labels)
        ++points_per_track[label.instance_id];
    const core::SE3 T_vehicle_world = out.frame.pose.T_world_vehicle.inverse();
    const Eigen::Vector3d lidar_world =
        out.frame.pose.T_world_vehicle * world.sensors.lidars.front().T_vehicle_lidar.translation();
    for (const Agent& agent : world.agents) {
        const core::Box3 box = world.box_world(agent, index);
        // In range, or seen by the LiDAR at all (a long bus whose centre is just out of range),
        // so that every labelled point has its box.
        const bool in_range =
            (box.center - lidar_world).head<2>().norm() <= world.scenario.truth.box_range_m;
        if (!in_range && points_per_track[agent.id] == 0) continue;
        FrameBox frame_box;
        frame_box.track_id = agent.id;
        frame_box.box = core::transform_box(T_vehicle_world, box);
        frame_box.num_points = points_per_track[agent.id];
        frame_box.difficulty = frame_box.num_points <= 5 ? 2 : 1;
        out.boxes.push_back(frame_box);
        ++out.stats.boxes;
        if (frame_box.num_points > 0) ++out.stats.boxes_with_points;
    }

    out.stats.lidar_rays = sweep.rays;
    out.stats.lidar_points = sweep.cloud.size();
    out.stats.parallax = count_parallax(scene, sweep.cloud, sweep.labels, out.views,
                                        world.scenario.truth.parallax_margin_m);
    for (const CameraView& view : out.views)
        out.frame.images.push_back(view.rgb);
    out.labels = std::move(sweep.labels);
    out.frame.lidar.push_back(std::move(sweep.cloud));
    return out;
}

}  // namespace zopp::synth
